// sinew::raster at the edges of its input (what a review found): no crash, no undefined
// behaviour, nothing drawn that is not there, work bounded by the image.
#include <sinew/raster/image.hpp>
#include <sinew/raster/raster.hpp>
#include <sinew/raster/text.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using namespace sinew::raster;

const Color white{255, 255, 255, 255};

std::size_t lit_pixels(const Image& image, int x0, int x1) {
    std::size_t n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = x0; x < x1; ++x) n += image.rgba[(std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * 4] != 0;
    return n;
}

}  // namespace

// get_pixel had no bounds check (set_pixel has): outside the image, or on an empty one, it
// read past the buffer (ASan: heap-buffer-overflow) or dereferenced null.
TEST(RasterEdges, GetPixelOutsideTheImageDoesNotReadPastIt) {
    const Image image(2, 2);
    const Color outside = get_pixel(image, 7, 9);
    EXPECT_EQ(outside.a, 0);
    const Image empty;
    const Color none = get_pixel(empty, 0, 0);  // null + 0: a segfault
    EXPECT_EQ(none.a, 0);
}

// A vertex with NaN passed reject_bits and clip_bits (every comparison false), and snap(NaN)
// converted NaN to int64 (UB; on x86 INT64_MIN, which the int32 cast makes 0): the vertex landed
// on window (0, 0) and the triangle painted a wedge to the top-left corner.
TEST(RasterEdges, MeshTriangleWithANanVertexDrawsNothing) {
    RasterTarget target(32, 32);
    target.clear();
    const float nan = std::nanf("");
    // The two real vertices are in the right half of the screen.
    const std::vector<glm::vec3> positions = {{0.5f, -0.5f, 0.0f}, {0.9f, 0.5f, 0.0f}, {nan, 0.0f, 0.0f}};
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    RasterOptions options;
    options.mode = ShadeMode::mask;
    options.cull_back_faces = false;
    const RasterStats stats = render_mesh(target, {positions, {}, indices}, glm::mat4(1), glm::mat4(1), options);
    EXPECT_EQ(stats.pixels, 0u);
    EXPECT_EQ(lit_pixels(target.color, 0, 16), 0u) << "pixels painted in the left half";
}

// draw_triangle with a NaN vertex and depth_test off wrote NaN into the depth buffer.
TEST(RasterEdges, DrawTriangleWithANanVertexLeavesTheDepthBufferFinite) {
    RasterTarget target(16, 16);
    target.clear();
    const float nan = std::nanf("");
    const std::array<ClipVertex, 3> v = {ClipVertex{{-0.9f, -0.9f, nan, 1}}, {{0.9f, -0.9f, 0, 1}}, {{0.0f, 0.9f, 0, 1}}};
    TriangleOptions options;
    options.depth_test = false;
    std::size_t fragments = 0;
    draw_triangle(target, v, [&](const Fragment&) { ++fragments; return white; }, options);
    std::size_t nan_depths = 0;
    for (float d : target.depth) nan_depths += std::isnan(d);
    EXPECT_EQ(nan_depths, 0u) << "of " << fragments << " fragments";
}

// A vertex at x = +inf (w = 1) was clipped against the guard band: t = 0 and 0 * inf = NaN, so
// the clipped polygon got NaN vertices, which landed on (0, 0) as above.
TEST(RasterEdges, DrawTriangleWithAnInfiniteVertexDrawsNothingOnTheFarSide) {
    RasterTarget target(32, 32);
    target.clear();
    const float inf = std::numeric_limits<float>::infinity();
    const std::array<ClipVertex, 3> v = {ClipVertex{{0.5f, -0.5f, 0, 1}}, {{0.9f, 0.5f, 0, 1}}, {{inf, 0.0f, 0, 1}}};
    TriangleOptions options;
    options.depth_test = false;
    std::size_t left = 0;
    draw_triangle(target, v, [&](const Fragment& f) { left += f.x < 16; return white; }, options);
    EXPECT_EQ(left, 0u) << "fragments in the left half, where no part of the triangle is";
}

// Enormous finite clip-space triangles (two cover the whole screen): the clipper's plane
// distances lost the guard band in float (from about 1e10 on the diagonal split between them
// landed in the wrong place) and 0 * inf made its vertices NaN near the float limit. In double,
// the split is exact to 1e18; past about 1e19 the guard band is under double's precision and
// the split wanders again (a limit of float clip coordinates, not a crash).
TEST(RasterEdges, EnormousFiniteTrianglesFillTheScreenOnce) {
    for (const float big : {1e12f, 1e18f}) {
        const std::array<ClipVertex, 3> a = {ClipVertex{{-big, -big, 0, 1}}, {{big, -big, 0, 1}}, {{big, big, 0, 1}}};
        const std::array<ClipVertex, 3> b = {ClipVertex{{-big, -big, 0, 1}}, {{big, big, 0, 1}}, {{-big, big, 0, 1}}};
        RasterTarget target(20, 10);
        target.clear();
        std::vector<int> counts(200, 0);
        TriangleOptions options;
        options.depth_test = false;
        auto counting = [&](const Fragment& f) { ++counts[std::size_t(f.y * 20 + f.x)]; return Color{}; };
        draw_triangle(target, a, counting, options);
        draw_triangle(target, b, counting, options);
        int wrong = 0;
        for (int c : counts) wrong += c != 1;
        EXPECT_EQ(wrong, 0) << "pixels not covered exactly once at " << big;
    }
}

// for_each_triangle_pixel (public, "window coordinates, pixels") snaps to 1/256 and multiplies
// int64 edges: vertices 1e8 pixels out overflowed them (UB). Within its documented +-2^21
// pixels a triangle around the whole 4x4 image covers all of it; beyond, it draws nothing.
TEST(RasterEdges, TrianglePixelsOfAHugeWindowTriangle) {
    int covered = 0;
    for_each_triangle_pixel({-2e6f, -2e6f}, {2e6f, -2e6f}, {0.0f, 2e6f}, {4, 4}, [&](int, int) { ++covered; });
    EXPECT_EQ(covered, 16);
    covered = 0;
    for_each_triangle_pixel({-1e8f, -1e8f}, {1e8f, -1e8f}, {0.0f, 1e8f}, {4, 4}, [&](int, int) { ++covered; });
    for_each_triangle_pixel({std::nanf(""), 0.0f}, {4.0f, 0.0f}, {0.0f, 4.0f}, {4, 4}, [&](int, int) { ++covered; });
    EXPECT_EQ(covered, 0);
}

// fill_triangle_sweep with vertices at the int limits: (t1.x - t0.x) * (t2.y - t0.y) is 2^64
// (the degenerate test) and sweep_x's 2 * num overflowed int64 (UB); both are 128-bit now.
TEST(RasterEdges, SweepOfATriangleAtTheIntLimits) {
    Image image(4, 4);
    const int lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
    fill_triangle_sweep(image, {lo, lo}, {hi, lo}, {0, hi}, white);
    // The triangle contains the image: every pixel is filled.
    EXPECT_EQ(lit_pixels(image, 0, 4), 16u);
}

// The guard band was 16384 / max(width, height) in NDC: under 1 for a target wider than 16384,
// so the clipper cut away visible parts of the screen.
TEST(RasterEdges, WideTargetIsCoveredToItsEdges) {
    const int width = 40000, height = 2;
    RasterTarget target(width, height);
    target.clear();
    const std::vector<glm::vec3> positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    const std::vector<std::uint32_t> indices = {0, 1, 2, 0, 2, 3};
    RasterOptions options;
    options.mode = ShadeMode::mask;
    options.cull_back_faces = false;
    const RasterStats stats = render_mesh(target, {positions, {}, indices}, glm::mat4(1), glm::mat4(1), options);
    EXPECT_EQ(stats.pixels, std::size_t(width) * height);
    EXPECT_NE(get_pixel(target.color, 0, 0).r, 0) << "the left edge is not drawn";
    EXPECT_NE(get_pixel(target.color, width - 1, 1).r, 0) << "the right edge is not drawn";
}

// text_width multiplied in int: at scale 2^29 one glyph is 5 * 2^29 pixels, which wrapped to a
// negative width (UB); draw_text returns the same.
TEST(RasterEdges, TextWidthAtAHugeScaleIsNotNegative) {
    EXPECT_GE(text_width("A", 1 << 29), 0);
    EXPECT_GE(text_height("A\nB", 1 << 28), 0);
}

// draw_text made scale^2 set_pixel calls per ink pixel, almost all outside the image: at scale
// 2^20 one 'M' was 10^12 calls (hours). Each ink cell is cut to the image first now.
TEST(RasterEdges, TextAtAHugeScaleIsBoundedByTheImage) {
    Image image(4, 4);
    draw_text(image, 0, 0, "M", white, 1 << 20);
    EXPECT_EQ(lit_pixels(image, 0, 4), 16u);  // the top-left of M's first column is ink
}

// Text placed just left of INT_MAX: pen_x + col * scale overflowed int (UB; UBSan reported it).
// Nothing is inside the image, so nothing may be drawn and nothing may overflow.
TEST(RasterEdges, TextFarOffTheImageDrawsNothing) {
    Image image(4, 4);
    draw_text(image, std::numeric_limits<int>::max() - 2, std::numeric_limits<int>::max() - 2, "WW\nWW", white, 1);
    EXPECT_EQ(lit_pixels(image, 0, 4), 0u);
}
