// sinew::lightmap at the edges of its input (what a review found): each case is one
// sinew::Error or finite output, never a crash, undefined behaviour or NaN texels.
#include <sinew/lightmap/atlas.hpp>
#include <sinew/lightmap/bake.hpp>
#include <sinew/lightmap/bvh.hpp>
#include <sinew/lightmap/output.hpp>

#include <sinew/animation/error.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace sinew;
using namespace sinew::lightmap;

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Either bake refuses with a sinew::Error, or every output texel is finite.
void expect_refused_or_finite(const Scene& scene, const BakeSettings& settings) {
    Lightmap map;
    try {
        map = bake(scene, settings);
    } catch (const Error&) {
        return;
    }
    std::size_t bad_light = 0, bad_direct = 0, bad_indirect = 0;
    for (const auto& v : map.light) bad_light += !finite(v);
    for (const auto& v : map.direct) bad_direct += !finite(v);
    for (const auto& v : map.indirect) bad_indirect += !finite(v);
    EXPECT_EQ(bad_light, 0u) << "texels of light that are NaN or inf, of " << map.light.size();
    EXPECT_EQ(bad_direct, 0u) << "texels of direct that are NaN or inf";
    EXPECT_EQ(bad_indirect, 0u) << "texels of indirect that are NaN or inf";
}

// A 2 x 2 ground under the default sun, and settings for one thread.
Scene sunlit_ground() {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -1, -1, 1, 1));
    scene.suns.push_back({});
    return scene;
}
BakeSettings one_thread() {
    BakeSettings settings;
    settings.threads = 1;
    return settings;
}

// Six small triangles, a BVH's worth (more than one leaf of 4).
std::vector<Triangle> some_triangles() {
    std::vector<Triangle> t;
    for (int i = 0; i < 6; ++i) {
        const float x = float(i) * 2.0f;
        t.push_back({{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}});
    }
    return t;
}

}  // namespace

// BakeSettings::ambient was not checked: a NaN (or inf) ambient made every texel NaN.
TEST(LightmapEdges, NonFiniteAmbientIsRefusedOrHarmless) {
    const Scene scene = sunlit_ground();
    BakeSettings settings = one_thread();
    settings.ambient = glm::vec3(std::nanf(""));
    expect_refused_or_finite(scene, settings);
    settings.ambient = glm::vec3(std::numeric_limits<float>::infinity());
    expect_refused_or_finite(scene, settings);
}

// A point light a hair above a face (on its texel centre, 1e-20 up): intensity * cos / r^2 with
// r^2 = 1e-40 overflowed, and the inf spread through dilation and the bounce.
TEST(LightmapEdges, PointLightJustAboveASurfaceGivesFiniteLight) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -1, -1, 1, 1));
    // (-0.0625, 0, 0.0625) is exactly the centre of texel (7, 7) at 8 texels a unit.
    scene.points.push_back({{-0.0625f, 1e-20f, 0.0625f}, glm::vec3(1.0f)});
    BakeSettings settings;
    settings.threads = 1;
    settings.atlas.texels_per_unit = 8.0f;
    expect_refused_or_finite(scene, settings);
    settings.bounce_samples = 4;
    expect_refused_or_finite(scene, settings);
}

// validate() accepts any finite intensity; 1e38 at half a unit was inf irradiance.
TEST(LightmapEdges, HugeFiniteLightGivesFiniteLight) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -1, -1, 1, 1));
    scene.points.push_back({{0.0f, 0.5f, 0.0f}, glm::vec3(1e38f)});
    BakeSettings settings;
    settings.threads = 1;
    expect_refused_or_finite(scene, settings);
}

// Bvh's public constructor: a triangle with a NaN (or infinite, or overflowing-centroid) vertex
// among more than a leaf's worth made bin_of convert NaN to int: an index of INT_MIN into the
// bins array, a segfault.
TEST(LightmapEdges, BvhOverANonFiniteTriangleDoesNotCrash) {
    for (const float bad : {std::nanf(""), std::numeric_limits<float>::infinity(), 3e38f}) {
        std::vector<Triangle> triangles = some_triangles();
        triangles.push_back({{bad, 0, 0}, {bad, 1, 0}, {bad, 0, 1}});
        const Bvh bvh(triangles);
        EXPECT_EQ(bvh.triangle_count(), triangles.size());
        EXPECT_TRUE(bvh.occluded({0.25f, 0.25f, 1.0f}, {0, 0, -1}, 10.0f));
    }
}

// The gutter was only checked for >= 2; 2 * gutter overflowed int in the packer, the atlas came
// out 0x0 with a chart at x = 2^30, and bake() wrote far past its vectors.
TEST(LightmapEdges, HugeGutterIsRefused) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -1, -1, 1, 1));
    AtlasSettings atlas;
    atlas.gutter = 1 << 30;
    try {
        const Atlas a = build_atlas(scene, atlas);
        ADD_FAILURE() << "build_atlas accepted a gutter of 2^30: atlas " << a.width << "x" << a.height << ", chart at "
                      << a.charts.at(0).x << "," << a.charts.at(0).y;
    } catch (const Error&) {
    }
    BakeSettings settings;
    settings.atlas = atlas;
    settings.threads = 1;
    EXPECT_THROW(bake(scene, settings), Error);
}

// max_size could be raised to INT_MAX; a huge density then gave charts of INT_MAX texels, and
// c.width + 2 * gutter overflowed (UB) instead of the "lower the texel density" error.
TEST(LightmapEdges, HugeDensityWithNoSizeLimitIsRefused) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -1, -1, 1, 1));
    AtlasSettings atlas;
    atlas.texels_per_unit = 1e30f;
    atlas.max_size = std::numeric_limits<int>::max();
    try {
        const Atlas a = build_atlas(scene, atlas);
        ADD_FAILURE() << "build_atlas accepted an atlas of " << a.width << "x" << a.height;
    } catch (const Error&) {
    }
}

// texel_density_for returned inf for a huge budget and 0 for a tiny one (both refused later by
// build_atlas as "not a finite positive number"): it refuses them itself.
TEST(LightmapEdges, DensityForABudgetIsFinitePositive) {
    Scene scene;
    scene.meshes.push_back(make_ground("ground", -1, -1, 1, 1));
    for (const double budget : {1e300, 1e-300}) {
        try {
            const float d = texel_density_for(scene, budget);
            EXPECT_TRUE(std::isfinite(d) && d > 0.0f) << "budget " << budget << " gives density " << d;
        } catch (const Error&) {
        }
    }
}

// write_lightmap checked light's size but read ao and sun_visibility for each texel: a map
// whose other channels were short was read past their end (a segfault for empty ones).
TEST(LightmapEdges, WriteLightmapWithShortChannelsIsRefused) {
    Lightmap map;
    map.atlas.width = 4;
    map.atlas.height = 4;
    map.light.assign(16, glm::vec3(0.5f));  // ao and sun_visibility left empty
    const auto folder = std::filesystem::path(SINEW_TEST_OUT) / "lightmap_edges";
    EXPECT_THROW(write_lightmap(map, folder, "short", 0), Error);
}

// An empty name: DIR/.exr has no extension (a dot file), so the temporary was DIR/.exr.partial,
// which OpenImageIO cannot pick a format for, and the error said nothing after its colon:
// "lightmap: DIR/.exr: ".
TEST(LightmapEdges, WriteLightmapWithAnEmptyNameSaysWhatIsWrong) {
    const Scene scene = sunlit_ground();
    BakeSettings settings = one_thread();
    const Lightmap map = bake(scene, settings);
    const auto folder = std::filesystem::path(SINEW_TEST_OUT) / "lightmap_edges";
    std::string message = "(written)";
    try {
        write_lightmap(map, folder, "", 0);
    } catch (const Error& e) {
        message = e.what();
    }
    EXPECT_NE(message, "(written)");
    EXPECT_NE(message.back(), ' ') << "no reason after the colon: '" << message << "'";
    EXPECT_EQ(message.find('\n'), std::string::npos);
}

// preview_rgba8 sized its output by width * height but looped over light.size().
TEST(LightmapEdges, PreviewOfAMapWhoseLightIsLongerThanItsAtlas) {
    Lightmap map;  // 0 x 0 atlas
    map.light.assign(16, glm::vec3(0.5f));
    const auto rgba = preview_rgba8(map);
    EXPECT_EQ(rgba.size(), 0u);
}

// Lightmap::sample on an empty (default) map was clamp(x, 0, -1) and light[0] of an empty vector.
TEST(LightmapEdges, SampleOfAnEmptyMapDoesNotCrash) {
    const Lightmap map;
    const glm::vec3 v = map.sample({0.5f, 0.5f});
    EXPECT_TRUE(finite(v));
}
