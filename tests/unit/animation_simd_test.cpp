// The 4-joints-at-a-time paths against the one-joint-at-a-time ones: sampling in groups of 4
// (shared-time linear tracks) against each joint sampled alone, local-to-model composing 4
// locals at once against glm's general product, and the palette fused into the hierarchy pass
// against PaletteJob (mat4 and GPU rows), whole and over a joint range.
#include <sinew/animation/clip.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/isa.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/skeleton.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../worst.hpp"

using namespace sinew::animation;

namespace {

// 13 joints; joint 5 has its own times for scale and joint 12 a step rotation, so the sampler
// groups joints 0-3 and 6-9 and takes the others one at a time.
struct Rig {
    Skeleton skeleton;
    Clip clip;
    std::vector<glm::mat4> inverse_bind;
};

Rig make_rig(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const int n = 13;
    std::vector<std::string> names;
    std::vector<std::int32_t> parents;
    std::vector<Transform> rest;
    for (int j = 0; j < n; ++j) {
        names.push_back("j" + std::to_string(j));
        parents.push_back(j == 0 ? -1 : (j == 6 ? 2 : j - 1));  // a branch at joint 2
        rest.push_back({{u(rng), u(rng), u(rng)}, glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng))),
                        glm::vec3(1.0f + 0.3f * u(rng), 1.0f + 0.3f * u(rng), 1.0f + 0.3f * u(rng))});
    }
    Rig rig{Skeleton(names, parents, rest), Clip("c", 2.0f, std::size_t(n)), {}};
    for (int j = 0; j < n; ++j)
        rig.inverse_bind.push_back(glm::translate(glm::mat4(1.0f), {u(rng), u(rng), u(rng)}) *
                                   glm::mat4_cast(glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)))));
    std::vector<float> times;
    for (int k = 0; k <= 40; ++k) times.push_back(float(k) / 20.0f);
    for (int j = 0; j < n; ++j) {
        std::vector<glm::vec3> t, s;
        std::vector<glm::quat> r;
        glm::quat q = glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)));
        for (std::size_t k = 0; k < times.size(); ++k) {
            t.push_back({u(rng), u(rng), u(rng)});
            s.push_back({1.0f + 0.2f * u(rng), 1.0f + 0.2f * u(rng), 1.0f + 0.2f * u(rng)});
            // Turns of up to ~60 degrees between keys, some keys flipped to -q (the short way
            // round must still be taken), and every 13th key a turn of ~150 degrees (the
            // polynomial's range is exceeded: that group falls back to the scalar path).
            const float angle = k % 13 == 12 ? 2.6f : 1.0f * u(rng);
            q = glm::normalize(glm::angleAxis(angle, glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + 0.01f)) * q);
            r.push_back(k % 4 == 1 ? -q : q);
        }
        rig.clip.set_translation(std::size_t(j), times, t);
        rig.clip.set_rotation(std::size_t(j), times, r, j == 12 ? Interpolation::step : Interpolation::linear);
        if (j == 5)
            rig.clip.set_scale(std::size_t(j), std::span(times).first(20), std::span(s).first(20));
        else
            rig.clip.set_scale(std::size_t(j), times, s);
    }
    return rig;
}

// Joint j's tracks alone in a one-joint clip: the sampler's one-joint path.
Transform sample_alone(const Clip& clip, std::size_t j, float t) {
    Clip one("one", clip.duration(), 1);
    const auto tt = clip.translation(j);
    const auto rr = clip.rotation(j);
    const auto ss = clip.scale(j);
    one.set_translation(0, tt.times, tt.values, tt.interpolation);
    one.set_rotation(0, rr.times, rr.values, rr.interpolation);
    one.set_scale(0, ss.times, ss.values, ss.interpolation);
    SamplingContext context(one);
    Pose out(1);
    const Transform rest{};
    EXPECT_TRUE((SamplingJob{&one, t, Wrap::clamp, &context, std::span(&rest, 1), out}.run()));
    return out.joints[0];
}

float difference(const glm::mat4& a, const glm::mat4& b) {
    float d = 0.0f;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) d = sinew::test::worse(d, std::abs(a[c][r] - b[c][r]));
    return d;
}

}  // namespace

TEST(SimdSampling, GroupsOfFourMatchEachJointAlone) {
    const Rig rig = make_rig(7);
    SamplingContext context(rig.clip);
    Pose pose(rig.skeleton);
    int checked = 0;
    for (float t = -0.01f; t <= 2.02f; t += 0.0173f) {
        ASSERT_TRUE((SamplingJob{&rig.clip, t, Wrap::clamp, &context, rig.skeleton.rest(), pose}.run()));
        for (std::size_t j = 0; j < rig.skeleton.size(); ++j) {
            SCOPED_TRACE(testing::Message() << "t=" << t << " joint " << j);
            const Transform alone = sample_alone(rig.clip, j, t);
            const Transform& grouped = pose.joints[j];
            // Translation and scale: the same arithmetic lane by lane, so the same bits.
            EXPECT_EQ(grouped.translation, alone.translation);
            EXPECT_EQ(grouped.scale, alone.scale);
            // Rotation: 8 polynomial terms in the group, 4 or 8 alone; the same sign.
            for (int c = 0; c < 4; ++c) EXPECT_NEAR(grouped.rotation[c], alone.rotation[c], 1e-6f);
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000);
}

// One level's checks (the caller forces it); the first level's matrices are kept in first_*
// for the others to be compared with.
static void check_hierarchy_at_this_level(std::vector<glm::mat4>& first_models, std::vector<glm::mat4>& first_palette) {
    const Rig rig = make_rig(11);
    const std::size_t n = rig.skeleton.size();
    SamplingContext context(rig.clip);
    Pose pose(rig.skeleton);
    ASSERT_TRUE((SamplingJob{&rig.clip, 0.77f, Wrap::loop, &context, rig.skeleton.rest(), pose}.run()));
    const glm::mat4 root = glm::translate(glm::mat4(1.0f), {0.5f, -1.0f, 2.0f}) * glm::rotate(glm::mat4(1.0f), 0.4f, {0, 1, 0});
    std::vector<glm::mat4> models(n), palette(n), plain(n), expected_palette(n);
    std::vector<AffineRows> rows(n), expected_rows(n);
    LocalToModelJob fused{&rig.skeleton, pose.joints, models, root};
    fused.inverse_bind = rig.inverse_bind;
    fused.palette = palette;
    fused.rows = rows;
    ASSERT_TRUE(fused.validate());
    ASSERT_TRUE(fused.run());
    ASSERT_TRUE((LocalToModelJob{&rig.skeleton, pose.joints, plain, root}.run()));
    std::vector<std::uint16_t> identity;
    for (std::size_t j = 0; j < n; ++j) identity.push_back(std::uint16_t(j));
    ASSERT_TRUE((PaletteJob{plain, identity, rig.inverse_bind, expected_palette, expected_rows, {}}.run()));
    for (std::size_t j = 0; j < n; ++j) {
        SCOPED_TRACE(j);
        const std::int32_t p = rig.skeleton.parents()[j];
        const glm::mat4 definition = (p < 0 ? root : models[std::size_t(p)]) * to_matrix(pose.joints[j]);
        EXPECT_LT(difference(models[j], definition), 1e-5f);
        EXPECT_EQ(models[j], plain[j]);  // fusing changes nothing about the model matrices
        EXPECT_EQ(palette[j], expected_palette[j]);
        EXPECT_EQ(from_rows(rows[j]), from_rows(expected_rows[j]));
        EXPECT_LT(difference(palette[j], models[j] * rig.inverse_bind[j]), 1e-5f);
    }
    // A joint range (what an IK pass touched): joint 6 and its descendants, palette included.
    pose.joints[6].rotation = glm::angleAxis(1.0f, glm::vec3(0, 0, 1));
    std::vector<glm::mat4> before = models, before_palette = palette;
    LocalToModelJob range = fused;
    range.from = 6;
    ASSERT_TRUE(range.run());
    ASSERT_TRUE((LocalToModelJob{&rig.skeleton, pose.joints, plain, root}.run()));
    for (std::size_t j = 0; j < n; ++j) {
        SCOPED_TRACE(j);
        EXPECT_EQ(models[j], plain[j]);
        if (j < 6) {
            EXPECT_EQ(palette[j], before_palette[j]);
        }
        EXPECT_LT(difference(palette[j], plain[j] * rig.inverse_bind[j]), 1e-5f);
    }
    // A palette without its inverse binds, or too short, is refused.
    LocalToModelJob bad{&rig.skeleton, pose.joints, models};
    bad.palette = palette;
    EXPECT_FALSE(bad.validate());
    EXPECT_FALSE(bad.run());
    bad.inverse_bind = std::span(rig.inverse_bind).first(n - 1);
    EXPECT_FALSE(bad.validate());
    bad.inverse_bind = rig.inverse_bind;
    EXPECT_TRUE(bad.validate());
    bad.palette = {};
    EXPECT_FALSE(bad.validate());  // inverse binds with nowhere to write
    // The whole pass again, against the first level's.
    ASSERT_TRUE((LocalToModelJob{&rig.skeleton, pose.joints, plain, root}.run()));
    ASSERT_TRUE(fused.run());
    if (first_models.empty()) {
        first_models = plain;
        first_palette = palette;
    }
    for (std::size_t j = 0; j < n; ++j) {
        EXPECT_LT(difference(plain[j], first_models[j]), 1e-5f);
        EXPECT_LT(difference(palette[j], first_palette[j]), 1e-5f);
    }
}

// Each level the CPU has a path for, forced: the baseline (SSE2) and AVX2 + FMA, which
// broadcasts from memory and fuses the multiply-adds. Within a level every path (4 joints at a
// time, one alone, a joint range, the fused palette and PaletteJob) gives the same bits; across
// levels the matrices agree to float rounding.
TEST(SimdHierarchy, FourAtATimeAndFusedPaletteMatchTheDefinition) {
    std::vector<glm::mat4> first_models, first_palette;
    for (Isa isa : {Isa::baseline, Isa::avx2}) {
        if (!isa_available(isa)) continue;
        force_isa(isa);
        SCOPED_TRACE(isa_name(isa));
        check_hierarchy_at_this_level(first_models, first_palette);
    }
    force_isa(Isa::automatic);
}
