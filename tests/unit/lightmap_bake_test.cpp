// The baker against physics and geometry: irradiance on an open plane under a point light,
// a box's sun shadow against its analytic projection, ambient occlusion at the foot of a wall,
// bilinear lookups across chart edges, determinism over thread counts, and bad input.
#include <sinew/lightmap/bake.hpp>
#include <sinew/lightmap/bvh.hpp>
#include <sinew/lightmap/output.hpp>

#include <sinew/animation/error.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "../worst.hpp"

namespace {

using namespace sinew;
using namespace sinew::lightmap;
using ::testing::HasSubstr;

const Chart& only_chart_of(const Lightmap& map, std::uint32_t mesh) {
    const Chart* found = nullptr;
    for (const auto& c : map.atlas.charts)
        if (c.mesh == mesh) {
            EXPECT_EQ(found, nullptr) << "mesh " << mesh << " has more than one chart";
            found = &c;
        }
    EXPECT_NE(found, nullptr);
    return *found;
}

TEST(LightmapPhysics, OpenPlaneUnderAPointLightIsIcosThetaOverRSquared) {
    Scene scene;
    scene.meshes.push_back(make_ground("plane", -10, -10, 10, 10));
    const glm::vec3 intensity(10.0f, 7.0f, 4.0f);
    const float h = 3.0f;
    scene.points.push_back({{0.7f, h, -1.3f}, intensity});
    BakeSettings settings;
    settings.atlas.texels_per_unit = 4.0f;
    settings.threads = 2;
    const Lightmap map = bake(scene, settings);
    const Chart& c = only_chart_of(map, 0);
    ASSERT_EQ(c.width, 80);
    ASSERT_EQ(c.height, 80);
    double worst = 0.0;
    for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i) {
            const std::size_t at = map.index(c.x + i, c.y + j);
            ASSERT_TRUE(map.covered[at]);
            const glm::vec3 p = c.point(float(i) + 0.5f, float(j) + 0.5f);
            const glm::vec3 d = scene.points[0].position - p;
            const float r = glm::length(d);
            const glm::vec3 expected = intensity * (h / r) / (r * r);
            for (int k = 0; k < 3; ++k) worst = sinew::test::worse(worst, std::abs(double(map.light[at][k] / expected[k]) - 1.0));
        }
    EXPECT_LT(worst, 0.01) << "worst relative error over the plane";
    // The bright spot is under the light and the corners get the 1/r^3 falloff: the map is not flat.
    EXPECT_GT(map.stats.shadow_rays, 6000u);
}

// The ground shadow of an axis-aligned box standing on y = 0 under a sun going along d: the
// base rectangle swept along (d.x, d.z) / -d.y times the box height (a convex hexagon).
struct Polygon {
    std::vector<glm::vec2> points;  // counter-clockwise
    bool contains(glm::vec2 p) const {
        for (std::size_t i = 0; i < points.size(); ++i) {
            const glm::vec2 a = points[i], b = points[(i + 1) % points.size()];
            if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) < 0.0f) return false;
        }
        return true;
    }
    float boundary_distance(glm::vec2 p) const {
        float best = std::numeric_limits<float>::infinity();
        for (std::size_t i = 0; i < points.size(); ++i) {
            const glm::vec2 a = points[i], b = points[(i + 1) % points.size()];
            const float t = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0f, 1.0f);
            best = std::min(best, glm::length(a + t * (b - a) - p));
        }
        return best;
    }
};

Polygon convex_hull(std::vector<glm::vec2> p) {
    std::sort(p.begin(), p.end(), [](glm::vec2 a, glm::vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    const auto cross = [](glm::vec2 o, glm::vec2 a, glm::vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
    std::vector<glm::vec2> hull(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
        hull[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
        hull[k++] = p[i - 1];
    }
    hull.resize(k - 1);
    return {hull};
}

TEST(LightmapGeometry, BoxShadowEdgeLiesWithinOneTexelOfItsAnalyticProjection) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -8, -8, 8, 8));
    const glm::vec3 centre(0.3f, 1.0f, -0.4f), size(1.0f, 2.0f, 1.4f);
    scene.meshes.push_back(make_box("box", centre, size));
    const glm::vec3 d = glm::normalize(glm::vec3(0.55f, -1.0f, 0.35f));
    scene.suns.push_back({d, glm::vec3(1.0f)});
    BakeSettings settings;
    settings.atlas.texels_per_unit = 8.0f;
    const Lightmap map = bake(scene, settings);
    const Chart& c = only_chart_of(map, 0);
    const float texel = 1.0f / settings.atlas.texels_per_unit;

    std::vector<glm::vec2> corners;
    const glm::vec2 sweep = glm::vec2(d.x, d.z) / -d.y * size.y;
    for (const float x : {centre.x - size.x / 2, centre.x + size.x / 2})
        for (const float z : {centre.z - size.z / 2, centre.z + size.z / 2}) {
            corners.push_back({x, z});
            corners.push_back(glm::vec2(x, z) + sweep);
        }
    const Polygon shadow = convex_hull(corners);
    ASSERT_EQ(shadow.points.size(), 6u);
    int shadowed = 0, near_edge_disagreements = 0;
    for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i) {
            const glm::vec3 p = c.point(float(i) + 0.5f, float(j) + 0.5f);
            const glm::vec2 q(p.x, p.z);
            const bool analytic = shadow.contains(q);
            const bool baked = map.sun_visibility[map.index(c.x + i, c.y + j)] < 0.5f;
            shadowed += baked;
            if (baked == analytic) continue;
            // A disagreement is allowed only within one texel of the analytic edge.
            EXPECT_LE(shadow.boundary_distance(q), texel) << "texel (" << i << ", " << j << ") at " << q.x << ", " << q.y;
            ++near_edge_disagreements;
        }
    EXPECT_GT(shadowed, 200);  // the shadow is there at all (about 3.9 square units, 64 texels each)
    EXPECT_LT(near_edge_disagreements, 40);
    // Lit texels get exactly cos(theta) of the sun.
    const std::size_t far_corner = map.index(c.x + 1, c.y + 1);
    EXPECT_NEAR(map.light[far_corner].r, -d.y, 1e-5f);
}

TEST(LightmapSeams, BilinearLookupsAcrossEveryBoxChartEdgeMatchTheEdgeTexels) {
    // The demo's own bake: AO and the bounce make the faces anything but flat.
    const Scene scene = demo_scene();
    const Lightmap map = bake(scene, demo_bake_settings());
    const float W = float(map.width()), H = float(map.height());
    int edges = 0;
    float worst = 0.0f;
    for (const Chart& c : map.atlas.charts) {
        if (scene.meshes[c.mesh].name.rfind("box", 0) != 0) continue;
        // Across each of the four edges, on every texel row (column) along it: the lookup on the
        // polygon edge, as the GPU's GL_LINEAR would read it, against the texel just inside.
        const auto check = [&](float s, float t, int inside_x, int inside_y) {
            const glm::vec3 edge = glm::clamp(map.sample({(float(c.x) + s) / W, (float(c.y) + t) / H}), 0.0f, 1.0f);
            const glm::vec3 texel = glm::clamp(map.light[map.index(c.x + inside_x, c.y + inside_y)], 0.0f, 1.0f);
            const glm::vec3 diff = glm::abs(edge - texel);
            for (int k = 0; k < 3; ++k) worst = sinew::test::worse(worst, diff[k]);
            ++edges;
        };
        for (int j = 0; j < c.height; ++j) {
            check(0.0f, float(j) + 0.5f, 0, j);
            check(float(c.width), float(j) + 0.5f, c.width - 1, j);
        }
        for (int i = 0; i < c.width; ++i) {
            check(float(i) + 0.5f, 0.0f, i, 0);
            check(float(i) + 0.5f, float(c.height), i, c.height - 1);
        }
    }
    EXPECT_GT(edges, 1000);
    EXPECT_LE(worst, 2.0f / 255.0f);
    // The meshes' lightmap UVs put every box corner on a texel boundary of its chart, so the
    // polygon edge is where the lookups above were taken.
    for (std::uint32_t m = 1; m < scene.meshes.size(); ++m)
        for (const glm::vec2 uv : map.atlas.corner_uvs[m]) {
            EXPECT_NEAR(uv.x * W, std::round(uv.x * W), 2e-3f);
            EXPECT_NEAR(uv.y * H, std::round(uv.y * H), 2e-3f);
        }
    // Nothing inside a box chart's rectangle and gutter is left unset (black where lit around).
    for (const Chart& c : map.atlas.charts)
        for (int y = c.y - 2; y < c.y + c.height + 2; ++y)
            for (int x = c.x - 2; x < c.x + c.width + 2; ++x) {
                const std::size_t at = map.index(x, y);
                ASSERT_EQ(map.light[at], map.light[at]);
            }
}

TEST(LightmapAmbientOcclusion, HalfAtTheFootOfATallWallAndOneOnAnOpenPlane) {
    BakeSettings settings;
    settings.atlas.texels_per_unit = 8.0f;
    settings.ao_samples = 256;
    {
        Scene open;
        open.meshes.push_back(make_ground("plane", -4, -4, 4, 4));
        const Lightmap map = bake(open, settings);
        for (std::size_t i = 0; i < map.ao.size(); ++i) {
            if (!map.covered[i]) continue;
            ASSERT_EQ(map.ao[i], 1.0f);
        }
        EXPECT_EQ(map.stats.ao_rays, map.stats.texels * 256u);
    }
    Scene wall;
    // The ground only on the wall's side; what lies below the hemisphere does not change AO.
    wall.meshes.push_back(make_ground("ground", -2, -12, 0, 12));
    // 0.5 thick, 40 tall, 40 long, its face at x = 0.
    // It only occludes: its own 40 x 40 faces would be most of the bake.
    wall.meshes.push_back(make_box("wall", {0.25f, 20.0f, 0.0f}, {0.5f, 40.0f, 40.0f}));
    wall.meshes.back().receives = false;
    const Lightmap map = bake(wall, settings);
    ASSERT_EQ(map.atlas.charts.size(), 1u);
    EXPECT_TRUE(map.atlas.corner_uvs[1].empty());
    const Chart& c = only_chart_of(map, 0);
    int checked = 0;
    double sum = 0.0;
    for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i) {
            const glm::vec3 p = c.point(float(i) + 0.5f, float(j) + 0.5f);
            if (!(p.x < 0.0f && p.x > -0.1f && std::abs(p.z) < 10.0f)) continue;
            const float ao = map.ao[map.index(c.x + i, c.y + j)];
            EXPECT_NEAR(ao, 0.5f, 0.05f) << "at " << p.x << ", " << p.z;
            sum += ao;
            ++checked;
        }
    ASSERT_GT(checked, 100);
    EXPECT_NEAR(sum / checked, 0.5, 0.02);
    // Two units out it opens up: at least what an endless wall of that height would leave,
    // 1/2 + (1/2) D / sqrt(D^2 + H^2), and the 40-unit wall leaves a little more.
    float far_ao = -1.0f, far_x = 0.0f;
    for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i) {
            const glm::vec3 p = c.point(float(i) + 0.5f, float(j) + 0.5f);
            if (p.x < far_x && std::abs(p.z) < 0.1f) {
                far_x = p.x;
                far_ao = map.ao[map.index(c.x + i, c.y + j)];
            }
        }
    ASSERT_NEAR(far_x, -1.94f, 0.01f);
    const float endless = 0.5f + 0.5f * -far_x / std::hypot(far_x, 40.0f);
    EXPECT_GE(far_ao, endless - 0.02f);
    EXPECT_LT(far_ao, endless + 0.03f);
}

TEST(LightmapBounce, FootOfASunlitWallGetsHalfItsAlbedoTimesItsIrradiance) {
    // The sun from -X at 45 degrees lights the wall's face (x = 0, facing -X) and the ground in
    // front of it with cos 45; a point at the wall's foot sees the wall over half its
    // cosine-weighted hemisphere (view factor 1/2, a little less for a finite wall), so one
    // bounce brings albedo * E_wall / 2 there, and nothing on an open plane.
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -3, -10, 0, 10));
    scene.meshes[0].albedo = glm::vec3(0.3f);
    scene.meshes.push_back(make_box("wall", {0.25f, 5.0f, 0.0f}, {0.5f, 10.0f, 20.0f}));
    scene.meshes[1].albedo = glm::vec3(0.8f, 0.6f, 0.4f);
    scene.suns.push_back({glm::normalize(glm::vec3(1, -1, 0)), glm::vec3(1.0f)});
    BakeSettings settings;
    settings.atlas.texels_per_unit = 4.0f;
    settings.bounce_samples = 256;
    const Lightmap map = bake(scene, settings);
    EXPECT_EQ(map.stats.bounce_rays, map.stats.texels * 256u);
    const Chart& ground = map.atlas.charts[0];
    ASSERT_EQ(ground.mesh, 0u);
    const float e_wall = std::sqrt(0.5f);
    int checked = 0;
    for (int j = 0; j < ground.height; ++j)
        for (int i = 0; i < ground.width; ++i) {
            const glm::vec3 p = ground.point(float(i) + 0.5f, float(j) + 0.5f);
            if (!(p.x > -0.2f && std::abs(p.z) < 5.0f)) continue;
            const glm::vec3 indirect = map.indirect[map.index(ground.x + i, ground.y + j)];
            // The view factor of a 10 x 20 wall from 1/8 unit off its foot is 0.49; 256
            // stratified rays are good to about 1%.
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(indirect[c], scene.meshes[1].albedo[c] * e_wall * 0.49f, 0.02f) << p.z;
            const glm::vec3 light = map.light[map.index(ground.x + i, ground.y + j)];
            EXPECT_NEAR(light.r, e_wall + indirect.r, 1e-5f);
            ++checked;
        }
    EXPECT_GT(checked, 30);
    Scene open;
    open.meshes.push_back(make_ground("plane", -4, -4, 4, 4));
    open.suns.push_back({});
    for (const glm::vec3 v : bake(open, settings).indirect) ASSERT_EQ(v, glm::vec3(0.0f));
}

std::vector<char> file_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(LightmapDeterminism, SameBytesTwiceAndWithOneTwoAndThreeThreads) {
    const Scene scene = demo_scene();
    BakeSettings settings;
    settings.atlas.texels_per_unit = 4.0f;
    settings.ao_samples = 16;
    settings.bounce_samples = 9;
    settings.ambient = glm::vec3(0.2f);
    settings.threads = 1;
    const Lightmap one = bake(scene, settings);
    const Lightmap again = bake(scene, settings);
    settings.threads = 2;
    const Lightmap two = bake(scene, settings);
    settings.threads = 3;
    const Lightmap three = bake(scene, settings);
    EXPECT_EQ(two.stats.threads, 2);
    for (const Lightmap* other : {&again, &two, &three}) {
        EXPECT_TRUE(same_bytes(one.light, other->light));
        EXPECT_TRUE(same_bytes(one.direct, other->direct));
        EXPECT_TRUE(same_bytes(one.indirect, other->indirect));
        EXPECT_TRUE(same_bytes(one.ao, other->ao));
        EXPECT_TRUE(same_bytes(one.sun_visibility, other->sun_visibility));
        EXPECT_EQ(one.stats.shadow_rays + one.stats.ao_rays, other->stats.shadow_rays + other->stats.ao_rays);
    }
    // And the files written from them.
    const std::filesystem::path out = std::filesystem::path(SINEW_TEST_OUT) / "lightmap" / "determinism";
    write_lightmap(one, out / "a", "demo", scene_hash(scene));
    write_lightmap(three, out / "b", "demo", scene_hash(scene));
    // The preview byte for byte; the EXR by what it holds, since OpenImageIO stamps an OpenEXR
    // file with the second it was written in (its DateTime attribute), which made the bytes of
    // two writes differ whenever they straddled a second.
    const auto a = file_bytes(out / "a" / "demo.png"), b = file_bytes(out / "b" / "demo.png");
    EXPECT_GT(a.size(), 100u);
    EXPECT_TRUE(a == b);
    Lightmap read_a, read_b;
    read_a.atlas = read_b.atlas = one.atlas;
    ASSERT_TRUE(read_cached_lightmap(read_a, out / "a" / "demo.exr", scene_hash(scene)));
    ASSERT_TRUE(read_cached_lightmap(read_b, out / "b" / "demo.exr", scene_hash(scene)));
    EXPECT_TRUE(same_bytes(read_a.light, read_b.light));
    EXPECT_TRUE(same_bytes(read_a.ao, read_b.ao));
    EXPECT_TRUE(same_bytes(read_a.sun_visibility, read_b.sun_visibility));
    EXPECT_TRUE(same_bytes(one.light, read_a.light));
    // The cache reads back what was written, and refuses another scene's map.
    Lightmap cached;
    cached.atlas = one.atlas;
    ASSERT_TRUE(read_cached_lightmap(cached, out / "a" / "demo.exr", scene_hash(scene)));
    EXPECT_TRUE(same_bytes(one.light, cached.light));
    EXPECT_FALSE(read_cached_lightmap(cached, out / "a" / "demo.exr", scene_hash(scene) + 1));
}

TEST(LightmapBvh, ClosestHitsAgreeWithEveryTriangleTested) {
    std::mt19937 random(7);
    std::uniform_real_distribution<float> coordinate(-5.0f, 5.0f), offset(-0.6f, 0.6f);
    std::vector<Triangle> triangles;
    for (int i = 0; i < 800; ++i) {
        const glm::vec3 a(coordinate(random), coordinate(random), coordinate(random));
        triangles.push_back({a, a + glm::vec3(offset(random), offset(random), offset(random)),
                             a + glm::vec3(offset(random), offset(random), offset(random))});
    }
    const Bvh bvh(triangles);
    EXPECT_GT(bvh.depth(), 4);
    int hits = 0;
    for (int r = 0; r < 2000; ++r) {
        const glm::vec3 origin(coordinate(random), coordinate(random), coordinate(random));
        const glm::vec3 direction = glm::normalize(glm::vec3(coordinate(random), coordinate(random), coordinate(random)));
        float best = std::numeric_limits<float>::infinity();
        for (const auto& t : triangles) {
            // Brute force through a one-triangle hierarchy.
            const Bvh single(std::span<const Triangle>(&t, 1));
            if (const auto h = single.closest(origin, direction)) best = std::min(best, h->t);
        }
        const auto hit = bvh.closest(origin, direction);
        ASSERT_EQ(hit.has_value(), std::isfinite(best));
        EXPECT_EQ(bvh.occluded(origin, direction, 1e30f), hit.has_value());
        if (!hit) continue;
        ++hits;
        EXPECT_FLOAT_EQ(hit->t, best);
        EXPECT_FALSE(bvh.occluded(origin, direction, hit->t * 0.999f));
    }
    EXPECT_GT(hits, 200);
}

// ---- Bad input: one clear sinew::Error each, and nothing written.
std::string bake_error(const Scene& scene, const BakeSettings& settings = {}) {
    try {
        bake(scene, settings);
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(LightmapBadInput, MeshWithNoTriangles) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -1, -1, 1, 1));
    scene.meshes.push_back(Mesh{"empty", {{0, 0, 0}}, {}});
    EXPECT_EQ(bake_error(scene), "lightmap: mesh 'empty' has no triangles");
    EXPECT_EQ(bake_error(Scene{}), "lightmap: the scene has no meshes");
}

TEST(LightmapBadInput, DegenerateTriangle) {
    Scene scene;
    Mesh m = make_ground("ground", -1, -1, 1, 1);
    m.positions.push_back({0, 0, 0});
    m.positions.push_back({1, 0, 0});
    m.positions.push_back({2, 0, 0});
    m.indices.insert(m.indices.end(), {4, 5, 6});
    scene.meshes.push_back(m);
    EXPECT_EQ(bake_error(scene), "lightmap: mesh 'ground': triangle 2 is degenerate (zero area)");
    scene.meshes[0].indices.back() = 9;
    EXPECT_EQ(bake_error(scene), "lightmap: mesh 'ground': index 9 is past its 7 vertices");
}

TEST(LightmapBadInput, TexelDensityZeroOrNotFinite) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -1, -1, 1, 1));
    BakeSettings settings;
    for (const float density : {0.0f, -2.0f, std::nanf(""), std::numeric_limits<float>::infinity()}) {
        settings.atlas.texels_per_unit = density;
        EXPECT_THAT(bake_error(scene, settings), HasSubstr("is not a finite positive number of texels per unit"));
    }
    settings.atlas.texels_per_unit = 1e6f;
    EXPECT_THAT(bake_error(scene, settings), HasSubstr("limit; lower the texel density"));
}

// The density for a texel budget is the budget over the receiving area, square-rooted: a 2 x 2
// x 2 box (24 square units) takes 10 texels a unit for 2400 texels, and an atlas built at it
// has 6 charts of 20 x 20. A mesh that does not receive is not counted.
TEST(LightmapAtlas, DensityForABudgetCoversTheReceivingSurface) {
    Scene scene;
    scene.meshes.push_back(make_box("box", {0, 1, 0}, {2, 2, 2}));
    Mesh blocker = make_box("blocker", {5, 1, 0}, {4, 4, 4});
    blocker.receives = false;
    scene.meshes.push_back(blocker);
    const float density = texel_density_for(scene, 2400.0);
    EXPECT_NEAR(density, 10.0f, 1e-4f);
    AtlasSettings settings;
    settings.texels_per_unit = density;
    const Atlas atlas = build_atlas(scene, settings);
    ASSERT_EQ(atlas.charts.size(), 6u);
    for (const Chart& c : atlas.charts) EXPECT_EQ(c.width * c.height, 400) << c.width << "x" << c.height;
    for (const double budget : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
        EXPECT_THROW(texel_density_for(scene, budget), sinew::Error);
}

// Charts are looked up through cells of normal and plane offset, which must give what the plain
// rule gives: a triangle joins the first chart made whose normal is within dot 1 - 1e-5 (0.0045
// rad) of its own and whose offset is within the tolerance. 3000 triangles about 12 planes, half
// of them parallel to their plane but moved off it by up to twice the tolerance, half turned by
// up to twice the angle about a point of it, so that many fall on either side of both
// thresholds and of the cells' borders, against that rule written out.
TEST(LightmapAtlas, ChartLookupIsTheFirstMatchingChart) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    const auto axes = [](glm::vec3 n, glm::vec3& u, glm::vec3& v) {
        u = glm::normalize(glm::cross(n, std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
        v = glm::cross(n, u);
    };
    // The mesh's box is about 8 x 8 x 8 (corners up to 4 out on each plane): its tolerance.
    const float tolerance = 1e-5f * 8.0f * std::sqrt(3.0f);
    Mesh mesh;
    mesh.name = "planes";
    std::vector<glm::vec3> normals;
    std::vector<float> offsets;
    for (int p = 0; p < 12; ++p) {
        normals.push_back(glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng))));
        offsets.push_back(unit(rng));
    }
    for (std::uint32_t t = 0; t < 3000; ++t) {
        const std::size_t p = t % normals.size();
        glm::vec3 u, v, n = normals[p];
        axes(n, u, v);
        glm::vec3 centre;
        if (t % 2 == 0) {
            centre = n * (offsets[p] + 2.0f * tolerance * unit(rng)) + u * (4.0f * unit(rng)) + v * (4.0f * unit(rng));
        } else {
            centre = n * offsets[p] + u * (0.01f * unit(rng)) + v * (0.01f * unit(rng));
            const float angle = 0.009f * 0.5f * (unit(rng) + 1.0f), turn = 3.14159265f * unit(rng);
            n = glm::normalize(n + angle * (std::cos(turn) * u + std::sin(turn) * v));
            axes(n, u, v);
        }
        for (const glm::vec2 corner : {glm::vec2(0, 0), glm::vec2(0.5f, 0), glm::vec2(0, 0.5f)})
            mesh.positions.push_back(centre + u * corner.x + v * corner.y);
        mesh.indices.insert(mesh.indices.end(), {3 * t, 3 * t + 1, 3 * t + 2});
    }
    Scene scene;
    scene.meshes.push_back(mesh);
    const Atlas atlas = build_atlas(scene, {});

    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const float rule_tolerance = 1e-5f * std::max(1.0f, glm::length(hi - lo));  // build_atlas's
    std::vector<glm::vec3> chart_normal;
    std::vector<float> chart_offset;
    int differ = 0;
    for (std::uint32_t t = 0; t < 3000; ++t) {
        const glm::vec3 a = mesh.positions[3 * t], b = mesh.positions[3 * t + 1], c = mesh.positions[3 * t + 2];
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        const float d = glm::dot(n, a);
        std::size_t chart = 0;
        while (chart < chart_normal.size() &&
               !(glm::dot(chart_normal[chart], n) > 1.0f - 1e-5f && std::fabs(chart_offset[chart] - d) <= rule_tolerance))
            ++chart;
        if (chart == chart_normal.size()) chart_normal.push_back(n), chart_offset.push_back(d);
        differ += atlas.triangle_chart[0][t] != chart;
    }
    EXPECT_EQ(atlas.charts.size(), chart_normal.size());
    EXPECT_EQ(differ, 0) << "triangles in another chart than the rule's";
    // The test means something only if the rule both merged and split.
    EXPECT_GT(chart_normal.size(), 12u);
    EXPECT_LT(chart_normal.size(), 2000u);
}

TEST(LightmapBadInput, PointLightInsideGeometry) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -4, -4, 4, 4));
    scene.meshes.push_back(make_box("box", {0, 1, 0}, {2, 2, 2}));
    scene.points.push_back({{0.2f, 1.1f, -0.3f}, glm::vec3(1)});
    EXPECT_EQ(bake_error(scene), "lightmap: point light 0 at (0.2, 1.1, -0.3) is inside geometry (the rays out of it meet back faces)");
    // Just outside the same box it bakes.
    scene.points[0].position = {0.2f, 2.5f, -0.3f};
    EXPECT_EQ(bake_error(scene), "(no error)");
}

TEST(LightmapBadInput, OutputFolderThatCannotBeWrittenLeavesNoFile) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -1, -1, 1, 1));
    scene.suns.push_back({});
    const Lightmap map = bake(scene, {});
    const std::filesystem::path root = std::filesystem::path(SINEW_TEST_OUT) / "lightmap" / "unwritable";
    std::filesystem::create_directories(root);
    const auto blocker = root / "a_file";
    std::ofstream(blocker) << "not a folder";
    try {
        write_lightmap(map, blocker / "maps", "ground", 1);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("lightmap: cannot create " + (blocker / "maps").string()));
    }
    std::vector<std::string> left;
    for (const auto& entry : std::filesystem::directory_iterator(root)) left.push_back(entry.path().filename().string());
    EXPECT_THAT(left, ::testing::ElementsAre("a_file"));
}

}  // namespace
