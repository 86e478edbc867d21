// Cascade fitting on the CPU: the split scheme, containment of every slice in its light box,
// texel snapping and size stability (and their absence with stable off), culling, validation.
#include <sinew/animation/error.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_map.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../worst.hpp"

namespace {

using namespace sinew::shadows;

CascadeCamera make_camera(glm::vec3 position, glm::vec3 forward, float fov, float aspect, float near_plane,
                          float far_plane) {
    CascadeCamera c;
    const glm::vec3 up = std::abs(glm::normalize(forward).y) > 0.95f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    c.view = glm::lookAt(position, position + forward, up);
    c.fov_y_degrees = fov;
    c.aspect = aspect;
    c.near_plane = near_plane;
    c.far_plane = far_plane;
    return c;
}

glm::vec3 random_direction(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    glm::vec3 d;
    do d = glm::vec3(n(rng), n(rng), n(rng));
    while (glm::length(d) < 1e-3f);
    return glm::normalize(d);
}

TEST(CascadeSplits, PracticalSchemeLogarithmicUniformAndAverage) {
    float log_splits[4], uniform_splits[4], half[4];
    practical_splits(1, 1000, 1.0f, log_splits);
    practical_splits(1, 1000, 0.0f, uniform_splits);
    practical_splits(1, 1000, 0.5f, half);
    const float expected_log[4] = {1, 10, 100, 1000};
    const float expected_uniform[4] = {1, 334, 667, 1000};
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(log_splits[i], expected_log[i], 1e-3f * expected_log[i]) << i;
        EXPECT_NEAR(uniform_splits[i], expected_uniform[i], 1e-3f) << i;
        EXPECT_NEAR(half[i], 0.5f * (expected_log[i] + expected_uniform[i]), 1e-3f) << i;
    }
}

TEST(CascadeSplits, ComputeUsesTheSchemeOrTheOverride) {
    const CascadeCamera camera = make_camera({0, 0, 0}, {0, 0, -1}, 60, 1.5f, 1, 1000);
    CascadeSettings s;
    s.count = 3;
    s.lambda = 1;
    CascadeSet set = compute_cascades(s, camera, {0, -1, 0});
    ASSERT_EQ(set.count, 3);
    EXPECT_NEAR(set.splits[1], 10, 1e-3);
    EXPECT_NEAR(set.cascades[2].near, 100, 1e-2);
    EXPECT_FLOAT_EQ(set.cascades[2].far, 1000);
    s.use_split_override = true;
    s.split_override = {2, 5, 20, 50};
    set = compute_cascades(s, camera, {0, -1, 0});
    ASSERT_EQ(set.count, 3);
    EXPECT_FLOAT_EQ(set.splits[0], 2);
    EXPECT_FLOAT_EQ(set.cascades[1].near, 5);
    EXPECT_FLOAT_EQ(set.cascades[1].far, 20);
    // The blend band widens a cascade's fitted slice into its predecessor.
    EXPECT_NEAR(set.cascades[1].fit_near, 5 - s.blend_band * 3, 1e-5);
}

// The light box's world corners go back to box_min / box_max through the light view, one bit
// per axis (what the reports draw as the box's edges).
TEST(CascadeFit, LightBoxCornersAreTheBoxInTheWorld) {
    const CascadeCamera camera = make_camera({1, 2, 3}, {0.3f, -0.2f, -1}, 60, 1.5f, 0.5f, 80);
    CascadeSettings s;
    s.count = 3;
    const CascadeSet set = compute_cascades(s, camera, glm::normalize(glm::vec3(0.4f, -1, 0.2f)));
    ASSERT_EQ(set.count, 3);
    for (int c = 0; c < set.count; ++c) {
        const Cascade& k = set.cascades[std::size_t(c)];
        const auto corners = light_box_corners(k);
        for (int i = 0; i < 8; ++i) {
            const glm::vec3 l(k.light_view * glm::vec4(corners[std::size_t(i)], 1.0f));
            const glm::vec3 want((i & 1) ? k.box_max.x : k.box_min.x, (i & 2) ? k.box_max.y : k.box_min.y,
                                 (i & 4) ? k.box_max.z : k.box_min.z);
            EXPECT_NEAR(glm::length(l - want), 0.0f, 1e-3f * (1.0f + glm::length(want))) << "cascade " << c << " corner " << i;
        }
    }
}

TEST(CascadeSettings, ValidateSaysWhatIsWrong) {
    CascadeSettings s;
    EXPECT_EQ(s.validate(), "");
    s.count = 9;
    EXPECT_EQ(s.validate(), "cascades: count 9 is outside 1..8");
    s.count = 2;
    s.lambda = 1.5f;
    EXPECT_EQ(s.validate(), "cascades: lambda 1.5 is outside 0..1");
    s.lambda = 0.5f;
    s.resolution = 8;
    EXPECT_EQ(s.validate(), "cascades: resolution 8 is outside 16..8192");
    s.resolution = 1024;
    s.use_split_override = true;
    s.split_override = {1, 5, 3};
    EXPECT_EQ(s.validate(), "cascades: split 2 (3) must be greater than split 1");
    CascadeCamera c;
    c.near_plane = 0;
    EXPECT_EQ(c.validate(), "cascades: near 0 must be greater than 0");
    c.near_plane = 2;
    c.far_plane = 1;
    EXPECT_EQ(c.validate(), "cascades: far 1 must be greater than near 2");
    // Invalid input gives an empty set, not a throw (this runs per frame).
    EXPECT_EQ(compute_cascades(s, c, {0, -1, 0}).count, 0);
}

// Every corner of every fitted slice, and every corner of the scene bounds on the light side,
// lies in the cascade's light box, for many random cameras and lights.
void check_containment(bool stable) {
    std::mt19937 rng(stable ? 1234u : 4321u);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int trial = 0; trial < 2000; ++trial) {
        const float near_plane = 0.05f + 5.0f * u(rng);
        const float far_plane = near_plane * (2.0f + 2000.0f * u(rng));
        const glm::vec3 position = (glm::vec3(u(rng), u(rng), u(rng)) - 0.5f) * 400.0f;
        const CascadeCamera camera =
            make_camera(position, random_direction(rng), 20 + 90 * u(rng), 0.5f + 2.5f * u(rng), near_plane, far_plane);
        CascadeSettings s;
        s.count = 1 + int(u(rng) * 7.99f);
        s.lambda = u(rng);
        s.resolution = 64 << int(u(rng) * 6.99f);
        s.stable = stable;
        Aabb scene{position - glm::vec3(50.0f), position + glm::vec3(50.0f, 80.0f, 50.0f)};
        const CascadeSet set = compute_cascades(s, camera, random_direction(rng), scene);
        ASSERT_EQ(set.count, s.count);
        for (int i = 0; i < set.count; ++i) {
            const Cascade& c = set.cascades[std::size_t(i)];
            const float tolerance = 1e-4f * (c.box_max.z - c.box_min.z + c.box_max.x - c.box_min.x);
            for (const glm::vec3& corner : c.corners) {
                const glm::vec3 l = glm::vec3(c.light_view * glm::vec4(corner, 1.0f));
                for (int k = 0; k < 3; ++k) {
                    ASSERT_GE(l[k], c.box_min[k] - tolerance) << "trial " << trial << " cascade " << i << " axis " << k;
                    ASSERT_LE(l[k], c.box_max[k] + tolerance) << "trial " << trial << " cascade " << i << " axis " << k;
                }
                // And in clip space, which is what the GPU clips against.
                const glm::vec4 clip = c.light_view_proj * glm::vec4(corner, 1.0f);
                for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(clip[k] / clip.w), 1.0f + 1e-4f) << trial;
            }
            // Casters anywhere in the scene bounds are never in front of the near plane.
            for (const glm::vec3& corner : scene.corners())
                ASSERT_LE((c.light_view * glm::vec4(corner, 1.0f)).z, c.box_max.z + tolerance) << trial;
            EXPECT_NEAR(c.texel_world_size * float(s.resolution), 2.0f * std::max(c.box_max.x, c.box_max.y),
                        1e-3f * c.texel_world_size * float(s.resolution));
            // The sphere holds the slice.
            for (const glm::vec3& corner : c.corners)
                ASSERT_LE(glm::distance(corner, c.sphere_center), c.sphere_radius * (1 + 1e-4f) + 1e-4f);
        }
    }
}

TEST(CascadeFit, EverySliceCornerInsideItsLightBoxStable) { check_containment(true); }
TEST(CascadeFit, EverySliceCornerInsideItsLightBoxTight) { check_containment(false); }

// The texel phase: where the world origin falls within a shadow-map texel, per cascade.
float phase_x(const Cascade& c, int resolution) {
    const float x = shadow_texel_position(c, resolution, glm::vec3(0.0f)).x;
    return x - std::floor(x);
}
float phase_distance(float a, float b) {
    const float d = std::abs(a - b);
    return std::min(d, 1.0f - d);
}

struct PhaseChange {
    float max_phase_change = 0;  // texels
    float max_size_change = 0;   // relative change of the ortho width
};

PhaseChange measure_translation(bool stable) {
    CascadeSettings s;
    s.count = 4;
    s.resolution = 1024;
    s.stable = stable;
    const glm::vec3 light = glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f));
    const glm::vec3 forward = glm::normalize(glm::vec3(0.3f, -0.2f, -1.0f));
    CascadeCamera camera = make_camera({3, 2, 5}, forward, 60, 16.0f / 9, 0.5f, 150);
    const CascadeSet first = compute_cascades(s, camera, light);
    PhaseChange result;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-0.45f, 0.45f);
    for (int frame = 1; frame <= 40; ++frame) {
        // Sub-texel steps of the finest cascade, in every direction.
        const float texel = first.cascades[0].texel_world_size;
        const glm::vec3 position = glm::vec3(3, 2, 5) + glm::vec3(u(rng), u(rng), u(rng)) * texel;
        camera = make_camera(position, forward, 60, 16.0f / 9, 0.5f, 150);
        const CascadeSet set = compute_cascades(s, camera, light);
        for (int i = 0; i < s.count; ++i)
            result.max_phase_change = sinew::test::worse(result.max_phase_change,
                                               phase_distance(phase_x(set.cascades[std::size_t(i)], s.resolution),
                                                              phase_x(first.cascades[std::size_t(i)], s.resolution)));
    }
    return result;
}

PhaseChange measure_rotation(bool stable) {
    CascadeSettings s;
    s.count = 4;
    s.resolution = 2048;
    s.stable = stable;
    const glm::vec3 light = glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f));
    std::mt19937 rng(11);
    const CascadeSet first = compute_cascades(s, make_camera({0, 1, 0}, {0, 0, -1}, 55, 1.5f, 0.3f, 300), light);
    PhaseChange result;
    for (int frame = 0; frame < 50; ++frame) {
        const CascadeSet set =
            compute_cascades(s, make_camera({0, 1, 0}, random_direction(rng), 55, 1.5f, 0.3f, 300), light);
        for (int i = 0; i < s.count; ++i) {
            const float a = first.cascades[std::size_t(i)].box_max.x, b = set.cascades[std::size_t(i)].box_max.x;
            result.max_size_change = std::max(result.max_size_change, std::abs(a - b) / a);
        }
    }
    return result;
}

TEST(CascadeStability, StableKeepsTexelPhaseUnderSubTexelMoves) {
    const PhaseChange stable = measure_translation(true);
    const PhaseChange tight = measure_translation(false);
    EXPECT_LT(stable.max_phase_change, 2e-3f);
    // The contrast: without snapping the grid slides with the camera.
    EXPECT_GT(tight.max_phase_change, 0.05f);
    std::printf("texel phase change under sub-texel moves: stable %.5f texel, tight %.5f texel\n",
                double(stable.max_phase_change), double(tight.max_phase_change));
}

TEST(CascadeStability, StableKeepsSizeWhenTheCameraTurns) {
    const PhaseChange stable = measure_rotation(true);
    const PhaseChange tight = measure_rotation(false);
    EXPECT_LT(stable.max_size_change, 1e-5f);
    EXPECT_GT(tight.max_size_change, 0.01f);
    std::printf("ortho size change under rotation: stable %.2e, tight %.3f\n", double(stable.max_size_change),
                double(tight.max_size_change));
}

TEST(CascadeCulling, BoxesTouchOnlyTheCascadesTheyOverlap) {
    CascadeSettings s;
    s.count = 3;
    s.lambda = 1;
    const CascadeCamera camera = make_camera({0, 2, 0}, {0, 0, -1}, 60, 1, 1, 1000);
    const Aabb scene{{-2000, -1, -2000}, {2000, 50, 2000}};
    const CascadeSet set = compute_cascades(s, camera, {0, -1, 0}, scene);
    const Aabb near_box{{-0.5f, 0, -5.5f}, {0.5f, 1, -4.5f}};     // in the first slice
    const Aabb far_box{{-5, 0, -505}, {5, 10, -495}};             // in the last slice only
    const Aabb behind{{-1, 0, 400}, {1, 1, 402}};                  // behind the camera
    const Aabb high_above{{-0.5f, 40, -5.5f}, {0.5f, 41, -4.5f}};  // above slice 0, toward the light
    EXPECT_TRUE(cascade_touches(set.cascades[0], near_box));
    EXPECT_FALSE(cascade_touches(set.cascades[2], near_box));
    EXPECT_FALSE(cascade_touches(set.cascades[0], far_box));
    EXPECT_TRUE(cascade_touches(set.cascades[2], far_box));
    for (int i = 0; i < 3; ++i) EXPECT_FALSE(cascade_touches(set.cascades[std::size_t(i)], behind)) << i;
    EXPECT_TRUE(cascade_touches(set.cascades[0], high_above));
    EXPECT_FALSE(cascade_touches(set.cascades[0], Aabb{}));
    EXPECT_EQ(cascade_mask(set, far_box), 4u);
    EXPECT_EQ(cascade_mask(set, behind), 0u);
    EXPECT_EQ(cascade_mask(set, near_box) & 1u, 1u);
    // Inside slice 0's light box (its bounding sphere's square) but beside the view frustum, and
    // the light straight down: its shadow falls where no pixel reads slice 0.
    const Aabb beside{{6.5f, 0, -6.5f}, {7.5f, 1, -5.5f}};
    const Cascade& c0 = set.cascades[0];
    const glm::vec3 l = glm::vec3(c0.light_view * glm::vec4(7.0f, 0.5f, -6.0f, 1.0f));
    ASSERT_TRUE(l.x > c0.box_min.x && l.x < c0.box_max.x && l.y > c0.box_min.y && l.y < c0.box_max.y);
    EXPECT_FALSE(cascade_touches(c0, beside));
}

// A scene whose bounds the camera does not see: no cascade has receivers, so nothing is drawn.
TEST(CascadeCulling, ASliceOutsideTheSceneCullsEverything) {
    const CascadeCamera camera = make_camera({0, 2, 0}, {0, 0, -1}, 60, 1, 1, 100);
    const Aabb scene{{-10, 0, 50}, {10, 5, 60}};  // behind the camera
    const CascadeSet set = compute_cascades(CascadeSettings{}, camera, {0, -1, 0}, scene);
    ASSERT_EQ(set.count, 4);
    for (int i = 0; i < set.count; ++i) {
        EXPECT_GT(set.cascades[std::size_t(i)].receiver_min.x, set.cascades[std::size_t(i)].receiver_max.x) << i;
        EXPECT_FALSE(cascade_touches(set.cascades[std::size_t(i)], scene)) << i;
        EXPECT_FALSE(cascade_touches(set.cascades[std::size_t(i)], Aabb{glm::vec3(-1e4f), glm::vec3(1e4f)})) << i;
    }
}

// The demo's case: a box near a camera looking down the ground, the light slanting away from
// it. The far slice's frustum reaches deep below the ground, where the box's shadow ray would
// meet it. Cut to a ground slab, the slice no longer does and the box is culled from it; with
// bounds that reach below, it is not.
TEST(CascadeCulling, TheSceneBoundsCutTheSliceBelowTheGround) {
    // Looking down at the ground ahead, so the far slices reach deep below it.
    const CascadeCamera camera = make_camera({0, 3, 0}, glm::normalize(glm::vec3(0, -0.5f, -1)), 60, 1, 1, 100);
    const glm::vec3 light = glm::normalize(glm::vec3(0, -1, -1));
    const Aabb box{{-0.5f, 0, -3.5f}, {0.5f, 2, -2.5f}};
    const CascadeSet slab = compute_cascades(CascadeSettings{}, camera, light, {{-100, 0, -120}, {100, 2, 10}});
    const CascadeSet tall = compute_cascades(CascadeSettings{}, camera, light, {{-100, -200, -120}, {100, 200, 10}});
    EXPECT_TRUE(cascade_touches(slab.cascades[0], box));
    EXPECT_FALSE(cascade_touches(slab.cascades[3], box));
    EXPECT_TRUE(cascade_touches(tall.cascades[3], box));
}

// Culling never drops a caster whose shadow some pixel reading the cascade needs: for random
// cameras and lights, a small box right above a random point of the fitted slice (toward the
// light) is drawn into that cascade.
TEST(CascadeCulling, NeverDropsACasterOverAReceiverOfTheSlice) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), t01(0.0f, 1.0f);
    int checked = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const glm::vec3 eye(u(rng) * 20, 2 + t01(rng) * 10, u(rng) * 20);
        const glm::vec3 forward = glm::normalize(glm::vec3(u(rng), -0.3f * t01(rng), u(rng)) + glm::vec3(0.01f));
        const CascadeCamera camera = make_camera(eye, forward, 30 + 60 * t01(rng), 0.5f + 2 * t01(rng), 0.2f, 200);
        const glm::vec3 light = glm::normalize(glm::vec3(u(rng), -0.2f - t01(rng), u(rng)));
        CascadeSettings s;
        s.count = 4;
        s.stable = trial % 2 == 0;
        const CascadeSet set = compute_cascades(s, camera, light, {{-500, -500, -500}, {500, 500, 500}});
        for (int i = 0; i < set.count; ++i) {
            const Cascade& c = set.cascades[std::size_t(i)];
            // A point of the slice: trilinear in its corners (near 4 then far 4).
            const float a = t01(rng), b = t01(rng), d = t01(rng);
            const auto bilerp = [&](int o) {
                const auto& k = c.corners;
                return glm::mix(glm::mix(k[o + 0], k[o + 1], a), glm::mix(k[o + 3], k[o + 2], a), b);
            };
            const glm::vec3 receiver = glm::mix(bilerp(0), bilerp(4), d);
            const glm::vec3 caster = receiver - light * (0.5f + 5.0f * t01(rng));
            const Aabb box{caster - glm::vec3(0.01f), caster + glm::vec3(0.01f)};
            EXPECT_TRUE(cascade_touches(c, box)) << "trial " << trial << " cascade " << i;
            ++checked;
        }
    }
    EXPECT_EQ(checked, 800);
}

}  // namespace

namespace {

// shadow.glsl's per-axis scale and offset from light space gives what the full matrix gives.
TEST(CascadeTexture, ScaleAndOffsetFromLightSpaceEqualTheMatrix) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    float worst = 0;
    for (int trial = 0; trial < 100; ++trial) {
        const glm::vec3 eye(u(rng) * 50, 3 + u(rng) * 2, u(rng) * 50);
        const CascadeCamera camera =
            make_camera(eye, glm::normalize(glm::vec3(u(rng), -0.2f, u(rng)) + glm::vec3(0.01f)), 60, 1.7f, 0.3f, 300);
        CascadeSettings s;
        s.stable = trial % 2 == 0;
        const glm::vec3 light = glm::normalize(glm::vec3(u(rng), -0.1f - std::abs(u(rng)), u(rng)));
        const CascadeSet set = compute_cascades(s, camera, light, {{-400, -2, -400}, {400, 40, 400}});
        EXPECT_LT(glm::length(glm::vec3(set.light_space * glm::vec4(light, 0.0f)) - glm::vec3(0, 0, -1)), 1e-5f);
        for (int i = 0; i < set.count; ++i) {
            const CascadeTextureTransform t = cascade_texture_transform(set, i);
            const glm::mat4 full = shadow_texture_matrix(set.cascades[std::size_t(i)].light_view_proj);
            for (const glm::vec3& p : set.cascades[std::size_t(i)].corners) {
                const glm::vec3 expected = glm::vec3(full * glm::vec4(p, 1.0f));
                const glm::vec3 got = glm::vec3(set.light_space * glm::vec4(p, 1.0f)) * t.scale + t.offset;
                worst = sinew::test::worse(worst, glm::length(got - expected));
            }
        }
    }
    // Texture space is [0, 1]: 1e-5 is a fiftieth of a texel at 2048.
    EXPECT_LT(worst, 1e-5f);
    std::printf("scale/offset against the full matrix: worst %.2e (texture space)\n", double(worst));
}

}  // namespace

namespace {

// The footprint holds every corner of the box in texels (inside the map), with a texel spare.
TEST(CascadeFootprint, HoldsTheProjectedBox) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-8.0f, 8.0f);
    sinew::shadows::CascadeSettings settings;
    settings.count = 3;
    settings.resolution = 1024;
    sinew::engine::Camera camera;
    camera.position = {1, 5, 9};
    camera.target = {0, 0, 0};
    const auto set = sinew::shadows::compute_cascades(settings, sinew::shadows::cascade_camera(camera, 1.5f),
                                                      glm::normalize(glm::vec3(0.3f, -1, 0.2f)));
    int inside_map = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const glm::vec3 a(u(rng), u(rng) * 0.3f, u(rng)), b = a + glm::abs(glm::vec3(u(rng), u(rng), u(rng))) * 0.2f;
        const sinew::shadows::Aabb box{a, b};
        for (int i = 0; i < settings.count; ++i) {
            const auto& cascade = set.cascades[std::size_t(i)];
            const sinew::shadows::TexelRect r = sinew::shadows::cascade_footprint(cascade, settings.resolution, box);
            EXPECT_GE(r.x0, 0);
            EXPECT_LE(r.x1, settings.resolution);
            for (const glm::vec3& corner : box.corners()) {
                const glm::vec3 t = sinew::shadows::shadow_texel_position(cascade, settings.resolution, corner);
                if (t.x < 1 || t.y < 1 || t.x > float(settings.resolution - 1) || t.y > float(settings.resolution - 1)) continue;
                ++inside_map;
                ASSERT_FALSE(r.empty());
                EXPECT_LE(float(r.x0), t.x - 1.0f);
                EXPECT_GE(float(r.x1), t.x + 1.0f);
                EXPECT_LE(float(r.y0), t.y - 1.0f);
                EXPECT_GE(float(r.y1), t.y + 1.0f);
            }
        }
    }
    EXPECT_GT(inside_map, 1000);
    EXPECT_TRUE(sinew::shadows::cascade_footprint(set.cascades[0], settings.resolution, {}).empty());
    const sinew::shadows::Aabb far_away{{1e4f, 0, 1e4f}, {1e4f + 1, 1, 1e4f + 1}};
    EXPECT_TRUE(sinew::shadows::cascade_footprint(set.cascades[0], settings.resolution, far_away).empty());
}

TEST(ShadowDefines, CompileTheKernelAndTheCountInAndRefuseThemOutOfRange) {
    EXPECT_EQ(sinew::shadows::shadow_defines(),
              "#define SINEW_SHADOWS 1\n#define SINEW_SHADOW_PCF_RADIUS 0\n#define SINEW_SHADOW_CASCADES 8\n");
    EXPECT_NE(sinew::shadows::shadow_defines(0, 3).find("SINEW_SHADOW_CASCADES 3\n"), std::string::npos);
    EXPECT_THROW(sinew::shadows::shadow_defines(0, 0), sinew::Error);
    EXPECT_THROW(sinew::shadows::shadow_defines(0, sinew::shadows::max_cascades + 1), sinew::Error);
    EXPECT_NE(sinew::shadows::shadow_defines(2).find("SINEW_SHADOW_PCF_RADIUS 2\n"), std::string::npos);
    EXPECT_THROW(sinew::shadows::shadow_defines(-1), sinew::Error);
    EXPECT_THROW(sinew::shadows::shadow_defines(sinew::shadows::max_pcf_radius + 1), sinew::Error);
}

}  // namespace
