#pragma once
// The software rasterizer: Bresenham lines, triangles (the handbook's line sweep and an
// edge-function fill), a float depth buffer, flat / Gouraud / wireframe / mask shading.
// GL-free; an independent reference for what the GPU drew.
//
// Conventions (the same as GL with glDepthRange(0, 1)):
// - Clip space in, then w-divide, then the viewport covers the whole image:
//   window x = (ndc.x + 1) / 2 * width, window y = (1 - ndc.y) / 2 * height, so row 0 of the
//   Image is the top (ndc y = +1). Pixel (x, y) has its centre at (x + 0.5, y + 0.5).
// - Depth = ndc.z / 2 + 0.5 in [0, 1], interpolated linearly in window space; the test is
//   LESS against a buffer cleared to 1 (far).
// - Front faces are counter-clockwise in NDC (GL's default), i.e. clockwise on the image.
// - Triangles are clipped against the near and far planes (and, only where needed, a guard
//   band in x and y) before the divide, so a triangle crossing w = 0 draws its visible part.
// - Coverage: vertices snap to 1/256 pixel; a pixel is covered when its centre is inside, with
//   the top-left rule on edges, so triangles sharing an edge paint its pixels exactly once.
//   Degenerate (zero-area after snapping) triangles draw nothing.
// - Attributes are interpolated perspective-correctly (attribute / w and 1 / w are linear in
//   window space).
#include <sinew/raster/image.hpp>

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <span>
#include <utility>
#include <vector>

namespace sinew::raster {

struct Color {
    std::uint8_t r = 0, g = 0, b = 0, a = 255;
    friend bool operator==(const Color&, const Color&) = default;
};

Color get_pixel(const Image& image, int x, int y);
void set_pixel(Image& image, int x, int y, Color color);  // ignores pixels outside the image

// ---- Lines -------------------------------------------------------------------------------
// Bresenham with the integer error term, all octants, both endpoints included. The line is
// always walked from its canonical end (the smaller coordinate on the major axis), so a->b and
// b->a give the same pixels; an exact half step in the minor axis is not taken (rounds toward
// the canonical start). Calls plot(x, y) once per pixel, in order along the major axis.
template <class Plot>
void for_each_line_pixel(glm::ivec2 a, glm::ivec2 b, Plot&& plot);
// The same pixels, only those inside [0, size.x) x [0, size.y); work is bounded by the image.
template <class Plot>
void for_each_line_pixel(glm::ivec2 a, glm::ivec2 b, glm::ivec2 size, Plot&& plot);

void draw_line(Image& image, glm::ivec2 a, glm::ivec2 b, Color color);

// ---- Triangle coverage (window coordinates, pixels, y down, any winding) ----------------
// Edge functions on 8-bit sub-pixel fixed point with the top-left rule; plot(x, y) once per
// covered pixel inside [0, size.x) x [0, size.y). Vertices within +-2^21 pixels; a triangle
// with one beyond (or not finite) draws nothing.
template <class Plot>
void for_each_triangle_pixel(glm::vec2 a, glm::vec2 b, glm::vec2 c, glm::ivec2 size, Plot&& plot);

// The handbook's line sweep on integer vertices: sort by y, walk the long edge and the two
// short ones, fill each row's span inclusively. Kept as the course's reference; shared edges
// are painted by both triangles (it has no fill rule).
template <class Plot>
void for_each_sweep_pixel(glm::ivec2 t0, glm::ivec2 t1, glm::ivec2 t2, glm::ivec2 size, Plot&& plot);
void fill_triangle_sweep(Image& image, glm::ivec2 t0, glm::ivec2 t1, glm::ivec2 t2, Color color);

// ---- Targets and meshes ------------------------------------------------------------------
namespace detail {
// A vertex after the divide: window position, its 1/256-pixel snap, attributes (not yet / w).
struct WindowVertex {
    float x, y, depth, inv_w;
    std::int32_t fx, fy;
    glm::vec4 attributes;
};
// A vertex after the vertex stage of render_mesh, kept small for the triangle loop; the
// window fields are valid when clip_bits == 0 (clipped triangles recompute clip positions).
struct ProjectedVertex {
    std::int32_t fx, fy;
    float depth, inv_w;
    float shade;  // Gouraud intensity
    std::uint32_t reject_bits, clip_bits;
};
}  // namespace detail

struct RasterTarget {
    Image color;
    std::vector<float> depth;  // width * height, row 0 at the top like color

    RasterTarget() = default;
    RasterTarget(int width, int height);
    int width() const { return color.width; }
    int height() const { return color.height; }
    void clear(Color background = {0, 0, 0, 255}, float far_depth = 1.0f);

    // Reused by render_mesh so that drawing a frame again does not allocate.
    std::vector<detail::ProjectedVertex> scratch;
};

enum class ShadeMode {
    flat,       // one colour per face: base * (ambient + (1 - ambient) * max(0, dot(n, light)))
    gouraud,    // the same per vertex from the vertex normals, interpolated
    wireframe,  // triangle edges with draw_line, no depth test
    mask,       // coverage only: base colour where a triangle is, depth untouched
};

enum class FillMethod { edge_function, line_sweep };

struct RasterOptions {
    ShadeMode mode = ShadeMode::flat;
    glm::vec3 light_direction{0, 0, 1};  // world space, towards the light; normalised here
    Color base{255, 255, 255, 255};
    float ambient = 0.0f;
    bool cull_back_faces = true;
    bool depth_test = true;                       // flat and gouraud
    FillMethod fill = FillMethod::edge_function;  // line_sweep: the handbook's, for comparison
};

// Triangles by index triplets; normals (one per position) are needed for Gouraud only. The
// face normal for flat shading is cross(p1 - p0, p2 - p0) in world space: outward for CCW.
struct RasterMesh {
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;
    std::span<const std::uint32_t> indices;
};

struct RasterStats {
    std::size_t triangles_in = 0;
    std::size_t culled = 0;     // back faces, degenerate or off-screen
    std::size_t clipped = 0;    // went through the clipper
    std::size_t pixels = 0;     // written
};

// Indices out of range throw sinew::Error before anything is drawn.
RasterStats render_mesh(RasterTarget& target, const RasterMesh& mesh, const glm::mat4& view_projection,
                        const glm::mat4& model, const RasterOptions& options);

// One clip-space triangle with attributes interpolated perspective-correctly; fragment is
// called for each covered pixel that passes the depth test and returns its colour.
struct ClipVertex {
    glm::vec4 position;
    glm::vec4 attributes{0.0f};
};
struct Fragment {
    int x = 0, y = 0;
    float depth = 0;
    glm::vec4 attributes{0.0f};
};
struct TriangleOptions {
    bool cull_back_faces = false;
    bool depth_test = true;
    bool depth_write = true;
};
void draw_triangle(RasterTarget& target, const std::array<ClipVertex, 3>& vertices,
                   const std::function<Color(const Fragment&)>& fragment, const TriangleOptions& options = {});

// ---- Silhouettes ---------------------------------------------------------------------------
// ---- Implementation of the templates -----------------------------------------------------
namespace detail {

inline constexpr int subpixel_bits = 8;
inline constexpr std::int64_t subpixel_one = std::int64_t(1) << subpixel_bits;

// Ceil of n / d for d > 0.
inline std::int64_t ceil_div(std::int64_t n, std::int64_t d) { return n >= 0 ? (n + d - 1) / d : -((-n) / d); }

// size == nullptr: no clipping.
template <class Plot>
void walk_line(glm::ivec2 a, glm::ivec2 b, const glm::ivec2* size, Plot& plot) {
    const bool steep = std::abs(std::int64_t(b.y) - a.y) > std::abs(std::int64_t(b.x) - a.x);
    if (steep) {
        std::swap(a.x, a.y);
        std::swap(b.x, b.y);
    }
    if (a.x > b.x) std::swap(a, b);
    const std::int64_t dx = std::int64_t(b.x) - a.x;
    const std::int64_t ady = std::abs(std::int64_t(b.y) - a.y);
    const int step_y = b.y >= a.y ? 1 : -1;
    std::int64_t first = 0, last = dx;
    std::int64_t minor_limit = -1;
    if (size) {
        const std::int64_t major_limit = steep ? size->y : size->x;
        minor_limit = steep ? size->x : size->y;
        first = std::max<std::int64_t>(0, -std::int64_t(a.x));
        last = std::min<std::int64_t>(dx, major_limit - 1 - a.x);
        if (first > last) return;
    }
    // err = 2 * dx * (ideal minor coordinate - pixel's); a minor step is taken once it passes
    // half a pixel, so an exact tie stays. Starting mid-line (clipped) uses the closed form of
    // the same recurrence: offset(i) = ceil((2 i |dy| - dx) / (2 dx)).
    // 128-bit: with ends near the int limits 2 * first * |dy| needs 65 bits.
    const __int128 along = __int128(2) * first * ady - dx, twice_dx = __int128(2) * dx;
    const std::int64_t offset =
        first == 0 ? 0 : std::int64_t(along >= 0 ? (along + twice_dx - 1) / twice_dx : -((-along) / twice_dx));
    std::int64_t err = std::int64_t(__int128(2) * first * ady - twice_dx * offset);
    // 64-bit so that stepping past an end at INT_MAX cannot overflow.
    std::int64_t x = a.x + first;
    std::int64_t y = a.y + step_y * offset;
    for (std::int64_t i = first; i <= last; ++i, ++x) {
        if (minor_limit < 0 || (y >= 0 && y < minor_limit)) {
            if (steep)
                plot(int(y), int(x));
            else
                plot(int(x), int(y));
        }
        err += 2 * ady;
        if (err > dx) {
            y += step_y;
            err -= 2 * dx;
        }
    }
}

// A triangle set up for the edge-function walk: values at the first pixel centre of the
// bounding box, with the top-left bias folded in so that "covered" is (e0 | e1 | e2) >= 0.
struct EdgeSetup {
    std::int64_t area = 0;  // twice the signed area in the input order, 1/256^2 pixel units
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
    std::int64_t e[3] = {};
    std::int64_t step_x[3] = {};
    std::int64_t step_y[3] = {};
};

// The largest window coordinate (pixels) the edge setup takes: 2^21 at 1/256 pixel keeps its
// products within 64 bits.
inline constexpr float max_window_coordinate = 2097152.0f;

// Round half up to 1/256 pixel; truncation plus a fix-up inlines where llrint/floor do not.
inline std::int64_t snap(float v) {
    const double r = double(v) * double(subpixel_one) + 0.5;
    const std::int64_t t = std::int64_t(r);
    return double(t) > r ? t - 1 : t;
}

// Fixed-point vertices in; returns false when there is nothing to walk (degenerate, outside
// the image, or with cull_positive a positive area: a back face in window coordinates).
// setup.area keeps the sign of the input winding.
[[gnu::always_inline]] inline bool setup_triangle(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t cx,
                           std::int64_t cy, glm::ivec2 size, EdgeSetup& s, bool cull_positive = false) {
    s.area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (s.area == 0 || (cull_positive && s.area > 0)) return false;
    if (s.area < 0) {
        std::swap(bx, cx);
        std::swap(by, cy);
    }
    constexpr std::int64_t half = subpixel_one / 2;
    const std::int64_t min_x = std::min({ax, bx, cx}), max_x = std::max({ax, bx, cx});
    const std::int64_t min_y = std::min({ay, by, cy}), max_y = std::max({ay, by, cy});
    const std::int64_t px0 = std::max<std::int64_t>(0, ceil_div(min_x - half, subpixel_one));
    const std::int64_t px1 = std::min<std::int64_t>(size.x - 1, (max_x - half) >> subpixel_bits);
    const std::int64_t py0 = std::max<std::int64_t>(0, ceil_div(min_y - half, subpixel_one));
    const std::int64_t py1 = std::min<std::int64_t>(size.y - 1, (max_y - half) >> subpixel_bits);
    if (px0 > px1 || py0 > py1) return false;
    s.x0 = int(px0), s.x1 = int(px1), s.y0 = int(py0), s.y1 = int(py1);
    const std::int64_t sx = px0 * subpixel_one + half, sy = py0 * subpixel_one + half;
    const std::int64_t vx[3] = {ax, bx, cx}, vy[3] = {ay, by, cy};
    for (int i = 0; i < 3; ++i) {
        // Edge i runs from vertex i+1 to i+2; it is positive inside (y down, area > 0).
        const int from = (i + 1) % 3, to = (i + 2) % 3;
        const std::int64_t dx = vx[to] - vx[from], dy = vy[to] - vy[from];
        const bool top_left = dy < 0 || (dy == 0 && dx > 0);
        s.e[i] = dx * (sy - vy[from]) - dy * (sx - vx[from]) - (top_left ? 0 : 1);
        s.step_x[i] = -dy * subpixel_one;
        s.step_y[i] = dx * subpixel_one;
    }
    return true;
}

// Calls span(y, first_x, last_x) for each row's covered run (a convex shape covers one run
// per row): the walk stops at the run's end instead of testing the rest of the box.
template <class Span>
void walk_triangle_spans(const EdgeSetup& s, Span& span) {
    // Locals, so that the callback's stores cannot alias the stepping state.
    const std::int64_t sx0 = s.step_x[0], sx1 = s.step_x[1], sx2 = s.step_x[2];
    const std::int64_t sy0 = s.step_y[0], sy1 = s.step_y[1], sy2 = s.step_y[2];
    const int x_begin = s.x0, x_end = s.x1, y_end = s.y1;
    std::int64_t r0 = s.e[0], r1 = s.e[1], r2 = s.e[2];
    for (int y = s.y0; y <= y_end; ++y) {
        std::int64_t e0 = r0, e1 = r1, e2 = r2;
        int x = x_begin;
        while (x <= x_end && (e0 | e1 | e2) < 0) {
            e0 += sx0, e1 += sx1, e2 += sx2;
            ++x;
        }
        const int first = x;
        while (x <= x_end && (e0 | e1 | e2) >= 0) {
            e0 += sx0, e1 += sx1, e2 += sx2;
            ++x;
        }
        if (x > first) span(y, first, x - 1);
        r0 += sy0, r1 += sy1, r2 += sy2;
    }
}

template <class Plot>
void walk_triangle(const EdgeSetup& s, Plot& plot) {
    auto span = [&](int y, int first, int last) {
        for (int x = first; x <= last; ++x) plot(x, y);
    };
    walk_triangle_spans(s, span);
}

inline std::int64_t floor_div(std::int64_t n, std::int64_t d) { return -ceil_div(-n, d); }

// x on the segment a-b at row y (a.y != b.y), rounded to nearest (ties up), exact integers.
// 128-bit products: int vertices span up to 2^32, their products 2^64.
inline int sweep_x(glm::ivec2 a, glm::ivec2 b, int y) {
    __int128 num = __int128(std::int64_t(b.x) - a.x) * (std::int64_t(y) - a.y);
    __int128 den = std::int64_t(b.y) - a.y;
    if (den < 0) num = -num, den = -den;
    // floor((2 num + den) / (2 den)), and x between a.x and b.x, so it fits int.
    const __int128 n = 2 * num + den, d = 2 * den;
    const __int128 q = n / d - ((n % d != 0) && ((n < 0) != (d < 0)) ? 1 : 0);
    return int(a.x + q);
}

template <class Span>
void sweep_spans(glm::ivec2 t0, glm::ivec2 t1, glm::ivec2 t2, glm::ivec2 size, Span& span) {
    // The handbook only rejects three equal y; any zero-area triangle draws nothing here.
    if (__int128(std::int64_t(t1.x) - t0.x) * (std::int64_t(t2.y) - t0.y) ==
        __int128(std::int64_t(t1.y) - t0.y) * (std::int64_t(t2.x) - t0.x))
        return;
    if (t0.y > t1.y) std::swap(t0, t1);
    if (t0.y > t2.y) std::swap(t0, t2);
    if (t1.y > t2.y) std::swap(t1, t2);
    // The handbook's loop stops before t2.y (the last row is lost) and casts the interpolated
    // points to int; rows run inclusively here with exact rounded integers.
    const int y_begin = std::max(t0.y, 0), y_end = std::min(t2.y, size.y - 1);
    for (int y = y_begin; y <= y_end; ++y) {
        const bool second_half = y > t1.y || t1.y == t0.y;
        int xa = sweep_x(t0, t2, y);
        int xb = second_half ? sweep_x(t1, t2, y) : sweep_x(t0, t1, y);
        if (xa > xb) std::swap(xa, xb);
        xa = std::max(xa, 0);
        xb = std::min(xb, size.x - 1);
        if (xa <= xb) span(y, xa, xb);
    }
}

}  // namespace detail

template <class Plot>
void for_each_line_pixel(glm::ivec2 a, glm::ivec2 b, Plot&& plot) {
    detail::walk_line(a, b, nullptr, plot);
}

template <class Plot>
void for_each_line_pixel(glm::ivec2 a, glm::ivec2 b, glm::ivec2 size, Plot&& plot) {
    if (size.x <= 0 || size.y <= 0) return;
    detail::walk_line(a, b, &size, plot);
}

template <class Plot>
void for_each_triangle_pixel(glm::vec2 a, glm::vec2 b, glm::vec2 c, glm::ivec2 size, Plot&& plot) {
    using detail::snap;
    // Past 2^21 pixels the 1/256-pixel edge products near 64 bits: such a triangle (or one
    // with a coordinate that is not finite) draws nothing. The mesh paths clip to a guard band
    // before they get here.
    for (const float v : {a.x, a.y, b.x, b.y, c.x, c.y})
        if (!(std::abs(v) <= detail::max_window_coordinate)) return;
    detail::EdgeSetup setup;
    if (detail::setup_triangle(snap(a.x), snap(a.y), snap(b.x), snap(b.y), snap(c.x), snap(c.y), size, setup))
        detail::walk_triangle(setup, plot);
}

template <class Plot>
void for_each_sweep_pixel(glm::ivec2 t0, glm::ivec2 t1, glm::ivec2 t2, glm::ivec2 size, Plot&& plot) {
    auto span = [&](int y, int first, int last) {
        for (int x = first; x <= last; ++x) plot(x, y);
    };
    detail::sweep_spans(t0, t1, t2, size, span);
}

}  // namespace sinew::raster
