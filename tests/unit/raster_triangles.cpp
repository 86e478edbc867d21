#include <sinew/animation/error.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/raster/raster.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <vector>

#include "../worst.hpp"

namespace {

using namespace sinew::raster;

struct TestMesh {
    std::vector<glm::vec3> positions, normals;
    std::vector<std::uint32_t> indices;
    RasterMesh view() const { return {positions, normals, indices}; }
};

// A (u, v) grid wrapped by surface(u, v) -> {position, normal}; cross(dP/du, dP/dv) must point
// outwards, then the triangles are CCW seen from outside.
TestMesh parametric(int nu, int nv, bool wrap_v, const std::function<std::pair<glm::vec3, glm::vec3>(float, float)>& surface) {
    TestMesh m;
    const int rows = wrap_v ? nv : nv + 1;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < nu; ++i) {
            auto [p, n] = surface(float(i) / float(nu), float(j) / float(nv));
            m.positions.push_back(p);
            m.normals.push_back(n);
        }
    auto at = [&](int i, int j) { return std::uint32_t((j % rows) * nu + (i % nu)); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

TestMesh torus(float major, float minor, int nu, int nv) {
    return parametric(nu, nv, true, [=](float u, float v) {
        const float t = 2 * std::numbers::pi_v<float> * u, p = 2 * std::numbers::pi_v<float> * v;
        const glm::vec3 n(std::cos(p) * std::cos(t), std::cos(p) * std::sin(t), std::sin(p));
        return std::pair((major + minor * std::cos(p)) * glm::vec3(std::cos(t), std::sin(t), 0) + minor * glm::vec3(0, 0, std::sin(p)), n);
    });
}

TestMesh sphere(float radius, int nu, int nv) {
    return parametric(nu, nv, false, [=](float u, float v) {
        const float t = 2 * std::numbers::pi_v<float> * u, p = std::numbers::pi_v<float> * (v - 0.5f);
        const glm::vec3 n(std::cos(p) * std::cos(t), std::cos(p) * std::sin(t), std::sin(p));
        return std::pair(radius * n, n);
    });
}

std::vector<int> coverage_counts(const std::vector<std::array<glm::vec2, 3>>& triangles, glm::ivec2 size) {
    std::vector<int> counts(std::size_t(size.x * size.y), 0);
    for (const auto& t : triangles)
        for_each_triangle_pixel(t[0], t[1], t[2], size, [&](int x, int y) { ++counts[std::size_t(y * size.x + x)]; });
    return counts;
}

// Inside the convex polygon (either winding) by more than eps, or outside by more than eps.
int side_of_polygon(const std::vector<glm::dvec2>& poly, glm::dvec2 p, double eps) {
    bool all_in = true;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        const glm::dvec2 e = b - a;
        const double d = (e.x * (p.y - a.y) - e.y * (p.x - a.x)) / glm::length(e);
        if (d < -eps) return -1;
        if (d < eps) all_in = false;
    }
    return all_in ? 1 : 0;
}

TEST(RasterTriangles, FanCoversItsDiskExactlyOnce) {
    const glm::ivec2 size(128, 128);
    for (int variant = 0; variant < 4; ++variant) {
        // Sub-pixel centres, a centre on a pixel centre, CW and CCW fans.
        const glm::vec2 centre = variant == 1 ? glm::vec2(64.5f, 64.5f) : glm::vec2(63.37f + variant, 64.81f);
        const int n = 13 + 10 * variant;
        const float radius = 50.3f;
        const bool clockwise = variant % 2 == 1;
        std::vector<std::array<glm::vec2, 3>> fan;
        std::vector<glm::dvec2> rim;
        for (int i = 0; i < n; ++i) {
            const float a0 = 2 * std::numbers::pi_v<float> * float(i) / float(n);
            const float a1 = 2 * std::numbers::pi_v<float> * float(i + 1) / float(n);
            const glm::vec2 p0 = centre + radius * glm::vec2(std::cos(a0), std::sin(a0));
            const glm::vec2 p1 = centre + radius * glm::vec2(std::cos(a1), std::sin(a1));
            fan.push_back(clockwise ? std::array{centre, p1, p0} : std::array{centre, p0, p1});
            rim.emplace_back(p0);
        }
        const std::vector<int> counts = coverage_counts(fan, size);
        int inside = 0;
        for (int y = 0; y < size.y; ++y)
            for (int x = 0; x < size.x; ++x) {
                const int count = counts[std::size_t(y * size.x + x)];
                ASSERT_LE(count, 1) << "pixel " << x << "," << y << " painted twice, variant " << variant;
                const int side = side_of_polygon(rim, {x + 0.5, y + 0.5}, 1e-3);
                if (side == 1) {
                    EXPECT_EQ(count, 1) << "hole at " << x << "," << y << ", variant " << variant;
                } else if (side == -1) {
                    EXPECT_EQ(count, 0) << "outside " << x << "," << y << ", variant " << variant;
                }
                inside += count;
            }
        EXPECT_GT(inside, 7500);
    }
}

TEST(RasterTriangles, TopLeftRuleOnPixelCentres) {
    // Quads split in two with every vertex on a pixel centre: edges pass through centres, and
    // the top-left rule gives each square [x0, x1) x [y0, y1) exactly.
    const glm::ivec2 size(40, 40);
    std::vector<std::array<glm::vec2, 3>> tris;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const glm::vec2 a(5.5f + 7 * i, 3.5f + 8 * j), b = a + glm::vec2(7, 0), c = a + glm::vec2(7, 8), d = a + glm::vec2(0, 8);
            tris.push_back({a, b, c});
            tris.push_back((i + j) % 2 ? std::array{a, c, d} : std::array{d, c, a});
        }
    const std::vector<int> counts = coverage_counts(tris, size);
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x)
            EXPECT_EQ(counts[std::size_t(y * size.x + x)], (x >= 5 && x < 33 && y >= 3 && y < 35) ? 1 : 0) << x << "," << y;
}

TEST(RasterTriangles, DegenerateTrianglesDrawNothing) {
    const glm::ivec2 size(32, 32);
    int drawn = 0;
    auto count = [&](int, int) { ++drawn; };
    for_each_triangle_pixel({3, 3}, {20, 20}, {10, 10}, size, count);          // collinear
    for_each_triangle_pixel({5.5f, 5.5f}, {5.5f, 5.5f}, {5.5f, 5.5f}, size, count);  // a point
    for_each_triangle_pixel({2, 7}, {29, 7}, {15, 7.0001f}, size, count);       // snaps to a line
    for_each_triangle_pixel({2, 2}, {2, 2}, {30, 30}, size, count);             // two equal vertices
    for_each_sweep_pixel({3, 3}, {20, 20}, {10, 10}, size, count);
    for_each_sweep_pixel({3, 7}, {20, 7}, {10, 7}, size, count);
    EXPECT_EQ(drawn, 0);

    RasterTarget target(32, 32);
    target.clear();
    const std::vector<glm::vec3> positions = {{-0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {0, 0, 0}};
    const std::vector<std::uint32_t> indices = {0, 1, 2, 0, 0, 1};
    RasterOptions options;
    options.cull_back_faces = false;
    for (ShadeMode mode : {ShadeMode::flat, ShadeMode::mask, ShadeMode::wireframe}) {
        options.mode = mode;
        const RasterStats stats = render_mesh(target, {positions, {}, indices}, glm::mat4(1), glm::mat4(1), options);
        EXPECT_EQ(stats.pixels, 0u);
        for (std::uint8_t v : target.color.rgba) ASSERT_TRUE(v == 0 || v == 255);
        for (std::size_t i = 0; i < target.color.rgba.size(); i += 4) ASSERT_EQ(target.color.rgba[i], 0);
    }
}

TEST(RasterTriangles, DepthOrderOfIntersectingTriangles) {
    // Identity projection: NDC in. A runs from z = -0.5 (left) to 0.5 (right), B the other way;
    // they cross at x = 0, so A is in front on the left, B on the right, in either draw order.
    const std::array<ClipVertex, 3> a = {ClipVertex{{-0.9f, -0.8f, -0.5f, 1}}, {{0.9f, -0.8f, 0.5f, 1}}, {{-0.9f, 0.8f, -0.5f, 1}}};
    const std::array<ClipVertex, 3> b = {ClipVertex{{-0.9f, -0.6f, 0.5f, 1}}, {{0.9f, -0.6f, -0.5f, 1}}, {{0.9f, 0.9f, -0.5f, 1}}};
    const Color red{255, 0, 0, 255}, blue{0, 0, 255, 255};
    for (int order = 0; order < 2; ++order) {
        RasterTarget target(100, 100);
        target.clear();
        auto draw_a = [&] { draw_triangle(target, a, [&](const Fragment&) { return red; }); };
        auto draw_b = [&] { draw_triangle(target, b, [&](const Fragment&) { return blue; }); };
        if (order == 0) draw_a(), draw_b();
        else draw_b(), draw_a();
        EXPECT_EQ(get_pixel(target.color, 30, 50), red);   // x_ndc = -0.39, A at z -0.2, B at 0.2
        EXPECT_EQ(get_pixel(target.color, 45, 50), red);
        EXPECT_EQ(get_pixel(target.color, 55, 50), blue);
        EXPECT_EQ(get_pixel(target.color, 70, 40), blue);
        EXPECT_NEAR(target.depth[std::size_t(50 * 100 + 30)], 0.5f + 0.5f * (-0.39f * 0.5f / 0.9f), 1e-4f);
    }
}

TEST(RasterTriangles, PerspectiveCorrectAttributes) {
    const int size = 96;
    const float fovy = glm::radians(60.0f);
    const glm::mat4 projection = glm::perspective(fovy, 1.0f, 0.1f, 100.0f);
    // A triangle slanting away from the camera; its attributes are its view-space position,
    // so the interpolated value at a pixel must be where that pixel's ray meets the plane.
    const glm::vec3 va(-1.5f, -1.0f, -2.0f), vb(1.5f, -1.0f, -8.0f), vc(0.2f, 1.5f, -3.0f);
    std::array<ClipVertex, 3> tri;
    const glm::vec3 view[3] = {va, vb, vc};
    for (int i = 0; i < 3; ++i) tri[i] = {projection * glm::vec4(view[i], 1), glm::vec4(view[i], 1)};
    const glm::vec3 normal = glm::cross(vb - va, vc - va);
    RasterTarget target(size, size);
    target.clear();
    double worst = 0, worst_affine = 0;
    int fragments = 0;
    glm::vec2 window[3];
    for (int i = 0; i < 3; ++i) {
        const glm::vec4 c = tri[i].position;
        window[i] = {(c.x / c.w * 0.5f + 0.5f) * size, (0.5f - c.y / c.w * 0.5f) * size};
    }
    draw_triangle(target, tri, [&](const Fragment& f) {
        const float nx = (f.x + 0.5f) / size * 2 - 1, ny = 1 - (f.y + 0.5f) / size * 2;
        const glm::vec3 ray(nx * std::tan(fovy / 2), ny * std::tan(fovy / 2), -1);
        const glm::vec3 hit = ray * (glm::dot(normal, va) / glm::dot(normal, ray));
        worst = sinew::test::worse(worst, double(glm::length(glm::vec3(f.attributes) - hit)));
        EXPECT_NEAR(f.attributes.w, 1.0f, 1e-4f);
        const glm::vec4 clip = projection * glm::vec4(hit, 1);
        EXPECT_NEAR(f.depth, clip.z / clip.w * 0.5f + 0.5f, 2e-5f);
        // Affine (window-space) interpolation, to show the test can tell the difference.
        const glm::vec2 p(f.x + 0.5f, f.y + 0.5f);
        auto cross2 = [](glm::vec2 u, glm::vec2 v) { return u.x * v.y - u.y * v.x; };
        const float area = cross2(window[1] - window[0], window[2] - window[0]);
        const float l1 = cross2(p - window[0], window[2] - window[0]) / area;
        const float l2 = cross2(window[1] - window[0], p - window[0]) / area;
        const glm::vec3 affine = va + l1 * (vb - va) + l2 * (vc - va);
        worst_affine = std::max(worst_affine, double(glm::length(affine - hit)));
        ++fragments;
        return Color{255, 255, 255, 255};
    });
    EXPECT_GT(fragments, 500);
    EXPECT_LT(worst, 2e-3);
    EXPECT_GT(worst_affine, 0.3);
}

TEST(RasterTriangles, FlatIntensityIsTheDotOfFaceNormalAndLight) {
    // Identity matrices: NDC = world. CCW in NDC, tilted, so n is not the z axis.
    const std::vector<glm::vec3> positions = {{-0.8f, -0.8f, 0.0f}, {0.8f, -0.7f, 0.4f}, {0.0f, 0.8f, 0.1f}};
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    const glm::vec3 n = glm::normalize(glm::cross(positions[1] - positions[0], positions[2] - positions[0]));
    RasterOptions options;
    options.light_direction = glm::vec3(0.3f, 0.2f, 1.0f);
    const float expected = 255.0f * glm::dot(n, glm::normalize(options.light_direction));
    ASSERT_GT(expected, 100.0f);
    RasterTarget target(64, 64);
    target.clear();
    const RasterStats stats = render_mesh(target, {positions, {}, indices}, glm::mat4(1), glm::mat4(1), options);
    EXPECT_GT(stats.pixels, 500u);
    const Color c = get_pixel(target.color, 32, 36);
    EXPECT_NEAR(float(c.r), expected, 0.5f);
    EXPECT_EQ(c.r, c.g);
    EXPECT_EQ(c.g, c.b);
    for (std::size_t i = 0; i < target.depth.size(); ++i)
        if (target.color.rgba[i * 4] != 0) {
            EXPECT_NEAR(target.color.rgba[i * 4], expected, 0.5f);
        }
}

TEST(RasterTriangles, FlatNormalIsTakenInWorldSpace) {
    // Non-uniform scale and a rotation (and a mirror): the face normal is cross(p1 - p0, p2 - p0)
    // of the world-space positions.
    const std::vector<glm::vec3> positions = {{-0.5f, -0.4f, 0.0f}, {0.4f, -0.3f, 0.3f}, {0.0f, 0.5f, 0.1f}};
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    for (float mirror : {1.0f, -1.0f}) {
        const glm::mat4 model = glm::rotate(glm::mat4(1), 0.5f, glm::vec3(0.2f, 1, 0.3f)) *
                                glm::scale(glm::mat4(1), glm::vec3(1.2f, 0.8f * mirror, 0.5f));
        glm::vec3 world[3];
        for (int i = 0; i < 3; ++i) world[i] = glm::vec3(model * glm::vec4(positions[std::size_t(i)], 1));
        const glm::vec3 n = glm::normalize(glm::cross(world[1] - world[0], world[2] - world[0]));
        RasterOptions options;
        options.cull_back_faces = false;
        options.light_direction = n.z > 0 ? glm::vec3(0.4f, -0.3f, 1.0f) : glm::vec3(0.4f, -0.3f, -1.0f);
        const float expected = 255.0f * glm::dot(n, glm::normalize(options.light_direction));
        ASSERT_GT(expected, 50.0f);
        RasterTarget target(64, 64);
        target.clear();
        render_mesh(target, {positions, {}, indices}, glm::mat4(1), model, options);
        const glm::vec3 centre = (world[0] + world[1] + world[2]) / 3.0f;
        const int x = int((centre.x * 0.5f + 0.5f) * 64), y = int((0.5f - centre.y * 0.5f) * 64);
        EXPECT_NEAR(float(get_pixel(target.color, x, y).r), expected, 0.5f) << "mirror " << mirror;
    }
}

TEST(RasterTriangles, BackFacesAreSkipped) {
    // The same triangle wound clockwise in NDC faces away (GL: CCW front).
    const std::vector<glm::vec3> positions = {{-0.8f, -0.8f, 0.0f}, {0.0f, 0.8f, 0.1f}, {0.8f, -0.7f, 0.4f}};
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    RasterTarget target(64, 64);
    target.clear();
    RasterOptions options;
    RasterStats stats = render_mesh(target, {positions, {}, indices}, glm::mat4(1), glm::mat4(1), options);
    EXPECT_EQ(stats.pixels, 0u);
    EXPECT_EQ(stats.culled, 1u);
    EXPECT_EQ(target.depth[32 * 64 + 32], 1.0f);
    options.cull_back_faces = false;
    stats = render_mesh(target, {positions, {}, indices}, glm::mat4(1), glm::mat4(1), options);
    EXPECT_GT(stats.pixels, 500u);
    EXPECT_LT(target.depth[32 * 64 + 32], 1.0f);
    EXPECT_EQ(get_pixel(target.color, 32, 36).r, 0);  // its normal points away from the light
}

TEST(RasterTriangles, GouraudInterpolatesVertexIntensities) {
    const std::vector<glm::vec3> positions = {{-0.9f, -0.9f, 0}, {0.9f, -0.9f, 0}, {-0.9f, 0.9f, 0}};
    const std::vector<glm::vec3> normals = {{0, 0, 1}, {1, 0, 0}, {0, 0, 1}};
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    RasterOptions options;
    options.mode = ShadeMode::gouraud;
    RasterTarget target(100, 100);
    target.clear();
    render_mesh(target, {positions, normals, indices}, glm::mat4(1), glm::mat4(1), options);
    // Intensity 1 at the left vertices, 0 at the right one; linear in x (ortho, w = 1).
    for (int x : {10, 30, 50, 70}) {
        const float ndc_x = (x + 0.5f) / 50.0f - 1.0f;
        const float expected = 255.0f * (1.0f - (ndc_x + 0.9f) / 1.8f);
        EXPECT_NEAR(get_pixel(target.color, x, 80).r, expected, 1.0f) << x;
    }
}

TEST(RasterTriangles, ClipsAtTheNearPlane) {
    const int size = 80;
    const float fovy = glm::radians(70.0f);
    const glm::mat4 projection = glm::perspective(fovy, 1.0f, 0.5f, 50.0f);
    // A floor triangle that reaches behind the camera (z > 0 in view space).
    const std::vector<glm::vec3> positions = {{-3, -1, -6}, {0, -1, 4}, {3, -1, -6}};  // CCW from above
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    RasterTarget target(size, size);
    target.clear();
    RasterOptions options;
    options.mode = ShadeMode::mask;
    const RasterStats stats = render_mesh(target, {positions, {}, indices}, projection, glm::mat4(1), options);
    EXPECT_EQ(stats.clipped, 1u);
    // Reference: a pixel is covered when its ray meets the triangle beyond the near plane.
    int mismatches = 0, covered = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const float nx = (x + 0.5f) / size * 2 - 1, ny = 1 - (y + 0.5f) / size * 2;
            const glm::vec3 ray(nx * std::tan(fovy / 2), ny * std::tan(fovy / 2), -1);
            bool hit = false;
            if (ray.y < 0) {
                const glm::vec3 p = ray * (-1.0f / ray.y);
                const float t = (p.z + 6) / 10;  // 0 at the far edge, 1 at the apex
                hit = -p.z > 0.5f && t >= 0 && t <= 1 && std::abs(p.x) <= 3 * (1 - t);
            }
            const bool drawn = get_pixel(target.color, x, y).r == 255;
            covered += hit;
            mismatches += hit != drawn;
        }
    EXPECT_GT(covered, 1000);
    EXPECT_LT(mismatches, 40);

    // Entirely behind the camera: nothing.
    const std::vector<glm::vec3> behind = {{-3, -1, 6}, {3, -1, 6}, {0, 1, 4}};
    target.clear();
    EXPECT_EQ(render_mesh(target, {behind, {}, indices}, projection, glm::mat4(1), options).pixels, 0u);
}

TEST(RasterTriangles, HugeTrianglesFillTheScreenOnce) {
    // Far outside the guard band: clipped in x and y, still watertight.
    const std::array<ClipVertex, 3> a = {ClipVertex{{-5000, -5000, 0, 1}}, {{5000, -5000, 0, 1}}, {{5000, 5000, 0, 1}}};
    const std::array<ClipVertex, 3> b = {ClipVertex{{-5000, -5000, 0, 1}}, {{5000, 5000, 0, 1}}, {{-5000, 5000, 0, 1}}};
    RasterTarget target(50, 30);
    target.clear();
    std::vector<int> counts(50 * 30, 0);
    TriangleOptions options;
    options.depth_test = false;
    auto counting = [&](const Fragment& f) { ++counts[std::size_t(f.y * 50 + f.x)]; return Color{}; };
    draw_triangle(target, a, counting, options);
    draw_triangle(target, b, counting, options);
    for (int c : counts) ASSERT_EQ(c, 1);
}

TEST(RasterTriangles, MeshFanThroughTheWholePipelineIsWatertight) {
    // A perspective-projected disk made of a fan: every pixel once (additive counting).
    TestMesh disk;
    disk.positions.push_back({0.1f, 0.05f, 0});
    const int n = 41;
    for (int i = 0; i < n; ++i) {
        const float a = 2 * std::numbers::pi_v<float> * float(i) / float(n);
        disk.positions.push_back({std::cos(a), std::sin(a), 0});
    }
    const glm::mat4 view_projection = glm::perspective(glm::radians(50.0f), 1.0f, 0.1f, 10.0f) *
                                      glm::lookAt(glm::vec3(0.3f, -1.0f, 2.2f), glm::vec3(0), glm::vec3(0, 0, 1));
    RasterTarget target(120, 120);
    target.clear();
    std::vector<int> counts(120 * 120, 0);
    TriangleOptions options;
    options.depth_test = false;
    for (int i = 0; i < n; ++i) {
        std::array<ClipVertex, 3> tri;
        const int idx[3] = {0, 1 + i, 1 + (i + 1) % n};
        for (int k = 0; k < 3; ++k) tri[k].position = view_projection * glm::vec4(disk.positions[std::size_t(idx[k])], 1);
        draw_triangle(target, tri, [&](const Fragment& f) { ++counts[std::size_t(f.y * 120 + f.x)]; return Color{255, 255, 255, 255}; }, options);
    }
    int total = 0;
    for (int c : counts) {
        ASSERT_LE(c, 1);
        total += c;
    }
    EXPECT_GT(total, 2000);
    // No holes: every pixel inside the lit region's rows is lit between its first and last.
    for (int y = 0; y < 120; ++y) {
        int first = -1, last = -1;
        for (int x = 0; x < 120; ++x)
            if (counts[std::size_t(y * 120 + x)]) (first < 0 ? first : last) = x, last = x;
        for (int x = first; first >= 0 && x <= last; ++x) EXPECT_EQ(counts[std::size_t(y * 120 + x)], 1) << x << "," << y;
    }
}

TEST(RasterTriangles, MaskOfASphereIsItsDisk) {
    const TestMesh ball = sphere(0.8f, 128, 64);
    RasterTarget target(200, 200);
    target.clear();
    RasterOptions options;
    options.mode = ShadeMode::mask;
    const glm::mat4 view_projection = glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, -2.0f, 2.0f);
    const RasterStats stats = render_mesh(target, ball.view(), view_projection, glm::mat4(1), options);
    std::size_t lit = 0;
    for (std::size_t i = 0; i < target.color.rgba.size(); i += 4) lit += target.color.rgba[i] == 255;
    const double expected = std::numbers::pi * 80.0 * 80.0;
    EXPECT_NEAR(double(lit), expected, 0.01 * expected);
    EXPECT_GE(stats.pixels, lit);
}

TEST(RasterTriangles, WireframeDrawsEdgesOnly) {
    const std::vector<glm::vec3> positions = {{-0.8f, -0.8f, 0}, {0.8f, -0.8f, 0}, {0.0f, 0.8f, 0}};
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    RasterTarget target(64, 64);
    target.clear();
    RasterOptions options;
    options.mode = ShadeMode::wireframe;
    render_mesh(target, {positions, {}, indices}, glm::mat4(1), glm::mat4(1), options);
    EXPECT_EQ(get_pixel(target.color, 6, 57).r, 255);   // window (6.4, 57.6): the first vertex
    EXPECT_EQ(get_pixel(target.color, 32, 57).r, 255);  // the bottom edge
    EXPECT_EQ(get_pixel(target.color, 32, 40).r, 0);    // inside
    std::size_t lit = 0;
    for (std::size_t i = 0; i < target.color.rgba.size(); i += 4) lit += target.color.rgba[i] == 255;
    EXPECT_GT(lit, 100u);
    EXPECT_LT(lit, 200u);
}

TEST(RasterTriangles, LineSweepFillsLikeTheEdgeFunction) {
    const glm::ivec2 size(80, 80);
    int both = 0, either = 0;
    std::vector<int> sweep(80 * 80, 0), edge(80 * 80, 0);
    for_each_sweep_pixel({10, 5}, {70, 30}, {25, 75}, size, [&](int x, int y) { ++sweep[std::size_t(y * 80 + x)]; });
    for_each_triangle_pixel({10.5f, 5.5f}, {70.5f, 30.5f}, {25.5f, 75.5f}, size, [&](int x, int y) { ++edge[std::size_t(y * 80 + x)]; });
    for (std::size_t i = 0; i < sweep.size(); ++i) {
        EXPECT_LE(sweep[i], 1);
        both += sweep[i] && edge[i];
        either += sweep[i] || edge[i];
    }
    EXPECT_GT(double(both) / either, 0.95);
    // The handbook's loop drops the last row; this one keeps it.
    EXPECT_EQ(sweep[std::size_t(75 * 80 + 25)], 1);
}

TEST(RasterTriangles, BadIndicesThrowBeforeDrawing) {
    const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const std::vector<std::uint32_t> indices = {0, 1, 3};
    RasterTarget target(8, 8);
    EXPECT_THROW(render_mesh(target, {positions, {}, indices}, glm::mat4(1), glm::mat4(1), {}), sinew::Error);
    RasterOptions gouraud;
    gouraud.mode = ShadeMode::gouraud;
    const std::vector<std::uint32_t> good = {0, 1, 2};
    EXPECT_THROW(render_mesh(target, {positions, {}, good}, glm::mat4(1), glm::mat4(1), gouraud), sinew::Error);
}

TEST(RasterTriangles, WritesShadedTorusImages) {
    const TestMesh ring = torus(1.0f, 0.4f, 96, 48);
    const glm::mat4 view_projection = glm::perspective(glm::radians(45.0f), 640.0f / 360.0f, 0.1f, 20.0f) *
                                      glm::lookAt(glm::vec3(0, -3.2f, 2.0f), glm::vec3(0), glm::vec3(0, 0, 1));
    const glm::mat4 model = glm::rotate(glm::mat4(1), 0.4f, glm::vec3(1, 0, 0));
    RasterTarget target(640, 360);
    std::filesystem::create_directories(SINEW_TEST_OUT);
    RasterOptions options;
    options.light_direction = glm::vec3(-0.5f, -1.0f, 1.2f);
    options.base = {255, 190, 120, 255};
    options.ambient = 0.1f;
    auto background = [&](int x, int y) {
        const auto* p = target.color.pixel(x, y);
        return p[0] == 30 && p[1] == 30 && p[2] == 40;
    };
    auto brightness = [&](int x, int y) {
        const auto* p = target.color.pixel(x, y);
        return int(p[0]) + p[1] + p[2];
    };
    std::vector<bool> filled_coverage;
    std::size_t filled_pixels = 0;
    for (ShadeMode mode : {ShadeMode::flat, ShadeMode::gouraud, ShadeMode::wireframe, ShadeMode::mask}) {
        SCOPED_TRACE(int(mode));
        options.mode = mode;
        target.clear({30, 30, 40, 255});
        const RasterStats stats = render_mesh(target, ring.view(), view_projection, model, options);
        const char* name[] = {"flat", "gouraud", "wireframe", "mask"};
        sinew::engine::save_image(target.color, std::filesystem::path(SINEW_TEST_OUT) / ("raster_torus_" + std::string(name[int(mode)]) + ".png"));
        std::vector<bool> coverage(std::size_t(target.width() * target.height()));
        std::size_t covered = 0;
        for (int y = 0; y < target.height(); ++y)
            for (int x = 0; x < target.width(); ++x)
                if (!background(x, y)) coverage[std::size_t(y * target.width() + x)] = true, ++covered;
        // The ring leaves the image's corners and the hole in its middle to the background.
        EXPECT_TRUE(background(5, 5) && background(634, 354) && background(320, 190));
        if (mode == ShadeMode::wireframe) {
            // Edges only: a fraction of the filled ring.
            EXPECT_GT(covered, filled_pixels / 10);
            EXPECT_LT(covered, filled_pixels);
            continue;
        }
        // The filled modes cover the same pixels: about 0.25 of the image for this framing.
        EXPECT_GT(covered, 640u * 360u / 5);
        EXPECT_LT(covered, 640u * 360u / 3);
        EXPECT_GE(stats.pixels, covered);  // some pixels are written twice (depth test passes)
        if (filled_coverage.empty()) {
            filled_coverage = coverage;
            filled_pixels = covered;
        } else {
            EXPECT_EQ(covered, filled_pixels);
            EXPECT_TRUE(coverage == filled_coverage);
        }
        const int front = brightness(250, 280), inside_back = brightness(320, 125);
        if (mode == ShadeMode::mask) {
            EXPECT_EQ(front, inside_back);  // one colour
        } else {
            // Lit from the front and above: the front of the tube is bright, the inside of the
            // far side, turned away from the light, is dark.
            EXPECT_GT(front, inside_back + 150) << front << " " << inside_back;
        }
    }
}

}  // namespace
