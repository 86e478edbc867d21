// The runtime against hand-computed values: interpolation, hierarchy, blending, palette, skinning.
#include <sinew/animation/blending.hpp>
#include <sinew/animation/clip.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/isa.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/skinning.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../worst.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

using namespace sinew::animation;

namespace {

constexpr float pi = 3.14159265358979f;

glm::quat axis_angle(float degrees, glm::vec3 axis) { return glm::angleAxis(glm::radians(degrees), glm::normalize(axis)); }

void expect_near(const glm::vec3& a, const glm::vec3& b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// Same rotation (q or -q).
void expect_same_rotation(const glm::quat& a, const glm::quat& b, float tol = 1e-5f) {
    EXPECT_NEAR(std::abs(glm::dot(a, b)), 1.0f, tol) << "a=(" << a.w << "," << a.x << "," << a.y << "," << a.z
                                                      << ") b=(" << b.w << "," << b.x << "," << b.y << "," << b.z << ")";
}

Skeleton single_joint() { return Skeleton({"root"}, {-1}, {Transform{}}); }

Transform sample_one(const Clip& clip, float t, Wrap wrap = Wrap::loop) {
    Skeleton s = single_joint();
    SamplingContext ctx(clip);
    Pose out(1);
    SamplingJob job{&clip, t, wrap, &ctx, s.rest(), out};
    EXPECT_TRUE(job.run());
    return out.joints[0];
}

}  // namespace

TEST(Sampling, StepHoldsTheEarlierKey) {
    Clip clip("step", 2.0f, 1);
    std::vector<float> times{0.0f, 1.0f, 2.0f};
    std::vector<glm::vec3> values{{0, 0, 0}, {10, 0, 0}, {20, 0, 0}};
    clip.set_translation(0, times, values, Interpolation::step);
    expect_near(sample_one(clip, 0.5f).translation, {0, 0, 0});
    expect_near(sample_one(clip, 1.0f).translation, {10, 0, 0});
    expect_near(sample_one(clip, 1.99f).translation, {10, 0, 0});
    expect_near(sample_one(clip, 2.0f, Wrap::clamp).translation, {20, 0, 0});
}

TEST(Sampling, LinearAndClampedAtTheEnds) {
    Clip clip("lerp", 3.0f, 1);
    std::vector<float> times{0.5f, 1.5f};
    std::vector<glm::vec3> values{{1, 2, 3}, {3, 2, 1}};
    clip.set_translation(0, times, values);
    expect_near(sample_one(clip, 1.0f).translation, {2, 2, 2});
    expect_near(sample_one(clip, 0.75f).translation, {1.5f, 2, 2.5f});
    expect_near(sample_one(clip, 0.1f).translation, {1, 2, 3});  // before the first key
    expect_near(sample_one(clip, 2.9f).translation, {3, 2, 1});  // after the last key
    // Missing channels keep the rest value.
    EXPECT_EQ(sample_one(clip, 1.0f).scale, glm::vec3(1.0f));
}

TEST(Sampling, LoopAndClampWrapTime) {
    EXPECT_NEAR(wrap_time(2.5f, 2.0f, Wrap::loop), 0.5f, 1e-6f);
    EXPECT_NEAR(wrap_time(-0.5f, 2.0f, Wrap::loop), 1.5f, 1e-6f);
    EXPECT_NEAR(wrap_time(2.5f, 2.0f, Wrap::clamp), 2.0f, 1e-6f);
    EXPECT_NEAR(wrap_time(-1.0f, 2.0f, Wrap::clamp), 0.0f, 1e-6f);
    EXPECT_EQ(wrap_time(5.0f, 0.0f, Wrap::loop), 0.0f);
    EXPECT_EQ(wrap_time(std::numeric_limits<float>::quiet_NaN(), 1.0f, Wrap::loop), 0.0f);
}

TEST(Sampling, ZeroDurationClipIsOnePose) {
    Clip clip("still", 0.0f, 1);
    std::vector<float> times{0.0f};
    std::vector<glm::vec3> values{{4, 5, 6}};
    clip.set_translation(0, times, values);
    for (float t : {0.0f, 0.3f, 7.0f, -2.0f}) expect_near(sample_one(clip, t).translation, {4, 5, 6});
}

TEST(Sampling, SlerpTakesTheShortPathAcrossTheFlip) {
    // 170 degrees and 190 degrees about Z: the short way round passes through 180, not 0.
    Clip clip("flip", 1.0f, 1);
    std::vector<float> times{0.0f, 1.0f};
    glm::quat a = axis_angle(170.0f, {0, 0, 1});
    // Files often store the next key with the opposite sign (q and -q are the same rotation).
    glm::quat b = -axis_angle(190.0f, {0, 0, 1});
    ASSERT_LT(glm::dot(a, b), 0.0f);
    std::vector<glm::quat> values{a, b};
    clip.set_rotation(0, times, values);
    expect_same_rotation(sample_one(clip, 0.5f).rotation, axis_angle(180.0f, {0, 0, 1}));
    expect_same_rotation(sample_one(clip, 0.25f).rotation, axis_angle(175.0f, {0, 0, 1}));
}

TEST(Sampling, PolynomialSlerpMatchesTrigonometricSlerp) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), t01(0.0f, 1.0f);
    float worst = 0.0f;
    for (int i = 0; i < 20000; ++i) {
        glm::quat a = glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)));
        glm::quat b = glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)));
        // Half the pairs close together, as keys a frame or a few apart are.
        if (i % 2) b = glm::normalize(a * glm::angleAxis(0.3f * u(rng), glm::normalize(glm::vec3(u(rng), u(rng), 1.0f))));
        if (glm::dot(a, b) < 0.0f) b = -b;
        float t = t01(rng);
        glm::quat expected = glm::slerp(a, b, t);
        glm::quat got = slerp_shortest(a, b, t);
        for (int k = 0; k < 4; ++k) worst = sinew::test::worse(worst, std::abs(expected[k] - got[k]));
    }
    EXPECT_LT(worst, 1e-6f);
}

TEST(Sampling, CubicSplineMatchesHandValues) {
    // One segment 0..2 s: p0 = 0, p1 = 1, out-tangent of key 0 = 1/s, in-tangent of key 1 = 0.
    // Hermite with dt = 2: p(s) = h00*0 + h10*2*1 + h01*1 + h11*2*0.
    Clip clip("cubic", 2.0f, 1);
    std::vector<float> times{0.0f, 2.0f};
    std::vector<glm::vec3> values{{9, 9, 9}, {0, 0, 0}, {1, 0, 0},    // in, value, out
                                  {0, 0, 0}, {1, 1, 1}, {9, 9, 9}};
    clip.set_translation(0, times, values, Interpolation::cubic);
    auto hand = [](float s) {
        float h10 = s * s * s - 2 * s * s + s, h01 = -2 * s * s * s + 3 * s * s;
        return glm::vec3(h10 * 2.0f * 1.0f + h01, h01, h01);
    };
    for (float s : {0.0f, 0.25f, 0.5f, 0.75f}) expect_near(sample_one(clip, 2.0f * s).translation, hand(s));
    // s = 0.5: h10 = 0.125, h01 = 0.5 -> x = 0.75, y = z = 0.5.
    expect_near(sample_one(clip, 1.0f).translation, {0.75f, 0.5f, 0.5f});
    expect_near(sample_one(clip, 2.0f, Wrap::clamp).translation, {1, 1, 1});
}

TEST(Sampling, CursorGivesTheSameAnswerAsASeek) {
    Clip clip("many", 2.0f, 1);
    std::vector<float> times;
    std::vector<glm::vec3> values;
    for (int k = 0; k <= 60; ++k) {
        times.push_back(k / 30.0f);
        values.push_back({std::sin(k * 0.3f), std::cos(k * 0.7f), float(k)});
    }
    clip.set_translation(0, times, values);
    // Rotation and scale on the same times: the sampler's shared-key path.
    std::vector<glm::quat> rotations;
    for (int k = 0; k <= 60; ++k) rotations.push_back(axis_angle(float(k * 37 % 360), {1, float(k % 3), 0.5f}));
    clip.set_rotation(0, times, rotations);
    clip.set_scale(0, times, values);
    Skeleton s = single_joint();
    SamplingContext playing(clip);
    Pose a(1), b(1);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> jump(-3.0f, 3.0f);
    float t = 0.0f;
    for (int i = 0; i < 2000; ++i) {
        t += (i % 50 == 49) ? jump(rng) : 1.0f / 60.0f;
        SamplingJob{&clip, t, Wrap::loop, &playing, s.rest(), a}.run();
        SamplingContext fresh(clip);
        SamplingJob{&clip, t, Wrap::loop, &fresh, s.rest(), b}.run();
        ASSERT_EQ(a.joints[0].translation, b.joints[0].translation) << "t=" << t;
        ASSERT_EQ(a.joints[0].rotation, b.joints[0].rotation) << "t=" << t;
        ASSERT_EQ(a.joints[0].scale, b.joints[0].scale) << "t=" << t;
    }
}

TEST(Sampling, ValidateRejectsMismatchedInputs) {
    Clip clip("c", 1.0f, 2);
    Skeleton s = single_joint();
    SamplingContext ctx(clip);
    Pose out(1);
    EXPECT_FALSE((SamplingJob{&clip, 0.0f, Wrap::loop, &ctx, s.rest(), out}.validate()));
    SamplingContext other;
    Pose two(2);
    EXPECT_FALSE((SamplingJob{&clip, 0.0f, Wrap::loop, &other, two.joints, two}.validate()));
    EXPECT_TRUE((SamplingJob{&clip, 0.0f, Wrap::loop, &ctx, two.joints, two}.validate()));
}

TEST(Clip, RefusesBadKeys) {
    Clip clip("bad", 1.0f, 1);
    std::vector<float> unsorted{0.0f, 1.0f, 0.5f};
    std::vector<glm::vec3> three(3, glm::vec3(0.0f));
    EXPECT_THROW(clip.set_translation(0, unsorted, three), sinew::Error);
    std::vector<float> times{0.0f, 1.0f};
    std::vector<glm::vec3> nan{{0, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}};
    EXPECT_THROW(clip.set_translation(0, times, nan), sinew::Error);
    std::vector<glm::vec3> one(1, glm::vec3(0.0f));
    EXPECT_THROW(clip.set_translation(0, times, one), sinew::Error);
    EXPECT_THROW(clip.set_translation(1, times, nan), sinew::Error);
    EXPECT_THROW(Clip("neg", -1.0f, 1), sinew::Error);
}

TEST(Clip, TracksOfAJointShareTheirTimes) {
    Clip clip("shared", 1.0f, 1);
    std::vector<float> times{0.0f, 0.5f, 1.0f};
    std::vector<glm::vec3> v(3, glm::vec3(1.0f));
    std::vector<glm::quat> q(3, glm::quat(1, 0, 0, 0));
    clip.set_translation(0, times, v);
    clip.set_rotation(0, times, q);
    clip.set_scale(0, times, v);
    EXPECT_EQ(clip.times().size(), 3u);
    EXPECT_EQ(clip.key_bytes(), 3 * 4 + 3 * (12 + 16 + 12));
}

TEST(Skeleton, ParentsMustComeFirst) {
    EXPECT_THROW(Skeleton({"a", "b"}, {1, -1}, {Transform{}, Transform{}}), sinew::Error);
    EXPECT_THROW(Skeleton({"a", "b"}, {-1, 1}, {Transform{}, Transform{}}), sinew::Error);
    EXPECT_THROW(Skeleton({"a", "b"}, {-1}, {Transform{}, Transform{}}), sinew::Error);
    Skeleton ok({"a", "b", "c"}, {-1, 0, 0}, {Transform{}, Transform{}, Transform{}});
    EXPECT_EQ(ok.find("c"), 2);
    EXPECT_EQ(ok.find("d"), -1);
    EXPECT_EQ(ok.depths(), (std::vector<int>{0, 1, 1}));
}

TEST(Hierarchy, ModelMatricesFollowParentOrder) {
    // root translated (1,0,0); child rotated 90 about Z and translated (0,2,0) in the root;
    // grandchild translated (3,0,0) and scaled 2 in the child.
    Transform root{{1, 0, 0}, glm::quat(1, 0, 0, 0), {1, 1, 1}};
    Transform child{{0, 2, 0}, axis_angle(90, {0, 0, 1}), {1, 1, 1}};
    Transform grand{{3, 0, 0}, glm::quat(1, 0, 0, 0), {2, 2, 2}};
    Skeleton s({"root", "child", "grand"}, {-1, 0, 1}, {root, child, grand});
    std::vector<glm::mat4> models(3);
    ASSERT_TRUE((LocalToModelJob{&s, s.rest(), models}.run()));
    expect_near(glm::vec3(models[1][3]), {1, 2, 0});
    // (3,0,0) rotated 90 about Z is (0,3,0): grandchild origin at (1,5,0).
    expect_near(glm::vec3(models[2][3]), {1, 5, 0});
    // A point (1,0,0) in the grandchild: scaled to 2, rotated to (0,2), at (1,7,0).
    expect_near(glm::vec3(models[2] * glm::vec4(1, 0, 0, 1)), {1, 7, 0});
    // Same as glm's general product.
    glm::mat4 expected = to_matrix(root) * to_matrix(child) * to_matrix(grand);
    for (int c = 0; c < 4; ++c) expect_near(glm::vec3(models[2][c]), glm::vec3(expected[c]));
}

TEST(Transform, DecomposeRoundTrips) {
    Transform t{{1, -2, 3}, axis_angle(33, {1, 2, 3}), {0.5f, 2.0f, 1.5f}};
    Transform back = decompose(to_matrix(t));
    expect_near(back.translation, t.translation);
    expect_near(back.scale, t.scale);
    expect_same_rotation(back.rotation, t.rotation);
}

TEST(Blending, WeightedAverageOfTwoPoses) {
    Pose a(1), b(1), out(1), rest(1);
    a.joints[0] = {{0, 0, 0}, axis_angle(0, {0, 0, 1}), {1, 1, 1}};
    b.joints[0] = {{4, 0, 0}, axis_angle(90, {0, 0, 1}), {3, 3, 3}};
    BlendLayer layers[] = {{a.joints, 1.0f, {}}, {b.joints, 1.0f, {}}};
    ASSERT_TRUE((BlendingJob{layers, {}, rest.joints, out.joints}.run()));
    expect_near(out.joints[0].translation, {2, 0, 0});
    expect_near(out.joints[0].scale, {2, 2, 2});
    expect_same_rotation(out.joints[0].rotation, axis_angle(45, {0, 0, 1}));
    // 3:1 weights, and signs of the quaternions do not matter.
    b.joints[0].rotation = -b.joints[0].rotation;
    BlendLayer weighted[] = {{a.joints, 0.75f, {}}, {b.joints, 0.25f, {}}};
    ASSERT_TRUE((BlendingJob{weighted, {}, rest.joints, out.joints}.run()));
    expect_near(out.joints[0].translation, {1, 0, 0});
    EXPECT_GT(std::abs(glm::dot(out.joints[0].rotation, axis_angle(22.5f, {0, 0, 1}))), 0.999f);
}

TEST(Blending, MasksSplitTheBody) {
    // Joint 0 (legs) from A, joint 1 (upper body) from B; joint 2 weighted by neither: rest.
    Pose a(3), b(3), out(3), rest(3);
    for (int j = 0; j < 3; ++j) {
        a.joints[j].translation = {1, 0, 0};
        b.joints[j].translation = {0, 1, 0};
        rest.joints[j].translation = {0, 0, 7};
    }
    std::vector<float> legs{1, 0, 0}, upper{0, 1, 0};
    BlendLayer layers[] = {{a.joints, 1.0f, legs}, {b.joints, 1.0f, upper}};
    ASSERT_TRUE((BlendingJob{layers, {}, rest.joints, out.joints}.run()));
    expect_near(out.joints[0].translation, {1, 0, 0});
    expect_near(out.joints[1].translation, {0, 1, 0});
    expect_near(out.joints[2].translation, {0, 0, 7});
}

TEST(Blending, AdditiveLayerAddsTheDifference) {
    Pose base(1), clip(1), reference(1), out(1);
    base.joints[0] = {{1, 0, 0}, axis_angle(30, {0, 0, 1}), {2, 2, 2}};
    reference.joints[0] = {{0, 5, 0}, axis_angle(10, {1, 0, 0}), {1, 1, 1}};
    clip.joints[0] = {{0, 6, 0}, axis_angle(10, {1, 0, 0}) * axis_angle(40, {0, 1, 0}), {1.5f, 1.5f, 1.5f}};
    BlendLayer layers[] = {{base.joints, 1.0f, {}}};
    AdditiveLayer full[] = {{clip.joints, reference.joints, 1.0f, {}}};
    ASSERT_TRUE((BlendingJob{layers, full, base.joints, out.joints}.run()));
    expect_near(out.joints[0].translation, {1, 1, 0});
    expect_near(out.joints[0].scale, {3, 3, 3});
    expect_same_rotation(out.joints[0].rotation, axis_angle(30, {0, 0, 1}) * axis_angle(40, {0, 1, 0}));
    AdditiveLayer half[] = {{clip.joints, reference.joints, 0.5f, {}}};
    ASSERT_TRUE((BlendingJob{layers, half, base.joints, out.joints}.run()));
    expect_near(out.joints[0].translation, {1, 0.5f, 0});
    expect_near(out.joints[0].scale, {2.5f, 2.5f, 2.5f});
    expect_same_rotation(out.joints[0].rotation, axis_angle(30, {0, 0, 1}) * axis_angle(20, {0, 1, 0}));
    // Masked out: the base is untouched.
    std::vector<float> none{0.0f};
    AdditiveLayer masked[] = {{clip.joints, reference.joints, 1.0f, none}};
    ASSERT_TRUE((BlendingJob{layers, masked, base.joints, out.joints}.run()));
    expect_near(out.joints[0].translation, {1, 0, 0});
}

TEST(Blending, CrossFadeIsContinuous) {
    Pose from(1), to(1), out(1), previous(1);
    from.joints[0] = {{0, 0, 0}, axis_angle(0, {0, 1, 0}), {1, 1, 1}};
    to.joints[0] = {{10, 0, 0}, axis_angle(120, {0, 1, 0}), {2, 2, 2}};
    const float duration = 0.5f, dt = 1.0f / 600.0f;
    CrossFadeJob{from.joints, to.joints, 0.0f, duration, previous.joints}.run();
    expect_near(previous.joints[0].translation, from.joints[0].translation);
    float largest_step = 0.0f;
    for (float t = dt; t <= duration + 2 * dt; t += dt) {
        ASSERT_TRUE((CrossFadeJob{from.joints, to.joints, t, duration, out.joints}.run()));
        largest_step = sinew::test::worse(largest_step, glm::length(out.joints[0].translation - previous.joints[0].translation));
        EXPECT_GT(std::abs(glm::dot(out.joints[0].rotation, previous.joints[0].rotation)), 0.9999f);
        previous = out;
    }
    // Smoothstep's steepest slope is 1.5 / duration: 10 units * 1.5 / 0.5 s * dt.
    EXPECT_LT(largest_step, 10.0f * 1.5f / duration * dt * 1.01f);
    expect_near(out.joints[0].translation, to.joints[0].translation);
    expect_same_rotation(out.joints[0].rotation, to.joints[0].rotation);
    EXPECT_FLOAT_EQ(crossfade_weight(0.25f, 0.5f), 0.5f);
    EXPECT_FLOAT_EQ(crossfade_weight(1.0f, 0.0f), 1.0f);
}

TEST(Palette, ModelTimesInverseBind) {
    std::vector<glm::mat4> models{glm::translate(glm::mat4(1.0f), {1, 2, 3}),
                                  glm::rotate(glm::mat4(1.0f), pi / 2, {0, 0, 1})};
    std::vector<std::uint16_t> joints{1, 0};
    std::vector<glm::mat4> inverse_bind{glm::translate(glm::mat4(1.0f), {0, -1, 0}),
                                        glm::scale(glm::mat4(1.0f), {2, 2, 2})};
    std::vector<glm::mat4> palette(2);
    std::vector<AffineRows> rows(2);
    std::vector<glm::mat3> normals(2);
    ASSERT_TRUE((PaletteJob{models, joints, inverse_bind, palette, rows, normals}.run()));
    // Slot 0: rotate(translate(p - (0,1,0))): (1,1,0) -> (1,0,0) -> (0,1,0).
    expect_near(glm::vec3(palette[0] * glm::vec4(1, 1, 0, 1)), {0, 1, 0});
    // Slot 1: translate(scale(p)): (1,1,1) -> (3,4,5).
    expect_near(glm::vec3(palette[1] * glm::vec4(1, 1, 1, 1)), {3, 4, 5});
    glm::vec4 p(0.3f, -2.0f, 5.0f, 1.0f);
    glm::vec3 from_rows_p(glm::dot(rows[0].rows[0], p), glm::dot(rows[0].rows[1], p), glm::dot(rows[0].rows[2], p));
    expect_near(from_rows_p, glm::vec3(palette[0] * p));
    // Uniform scale: the normal matrix is the rotation.
    expect_near(normals[1] * glm::vec3(0, 0, 1), {0, 0, 1});
    // Non-uniform: inverse transpose.
    glm::mat4 squash = glm::scale(glm::mat4(1.0f), {1, 4, 1});
    glm::vec3 n = glm::normalize(normal_matrix(squash) * glm::normalize(glm::vec3(1, 1, 0)));
    expect_near(n, glm::normalize(glm::vec3(1, 0.25f, 0)));
}

TEST(Skinning, LinearBlendMatchesHand) {
    std::vector<glm::mat4> palette{glm::translate(glm::mat4(1.0f), {2, 0, 0}),
                                   glm::rotate(glm::mat4(1.0f), pi / 2, {0, 0, 1})};
    std::vector<glm::u16vec4> slots{{0, 1, 0, 0}, {1, 0, 0, 0}};
    std::vector<glm::vec4> weights{{0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}};
    std::vector<glm::vec3> positions{{1, 0, 0}, {1, 0, 0}}, normals{{1, 0, 0}, {1, 0, 0}};
    std::vector<glm::vec3> out_p(2), out_n(2);
    SkinningJob job{SkinningMethod::linear, palette, {}, slots, weights, positions, normals, out_p, out_n};
    ASSERT_TRUE(job.validate());
    ASSERT_TRUE(job.run());
    // 0.5 * (3,0,0) + 0.5 * (0,1,0)
    expect_near(out_p[0], {1.5f, 0.5f, 0});
    expect_near(out_p[1], {0, 1, 0});
    expect_near(out_n[1], {0, 1, 0});
    expect_near(out_n[0], glm::normalize(glm::vec3(1, 1, 0)));
    slots[1] = {5, 0, 0, 0};
    EXPECT_FALSE(job.validate());
}

TEST(Skinning, NormalsUseTheInverseTransposeUnderNonUniformScale) {
    std::vector<glm::mat4> palette{glm::scale(glm::mat4(1.0f), {1, 4, 1})};
    std::vector<glm::u16vec4> slots{{0, 0, 0, 0}};
    std::vector<glm::vec4> weights{{1, 0, 0, 0}};
    std::vector<glm::vec3> positions{{1, 1, 0}}, normals{glm::normalize(glm::vec3(1, 1, 0))};
    std::vector<glm::vec3> out_p(1), out_n(1);
    ASSERT_TRUE((SkinningJob{SkinningMethod::linear, palette, {}, slots, weights, positions, normals, out_p, out_n}.run()));
    expect_near(out_p[0], {1, 4, 0});
    expect_near(out_n[0], glm::normalize(glm::vec3(1, 0.25f, 0)));
    // A mirror keeps the normal on the right side.
    palette[0] = glm::scale(glm::mat4(1.0f), {-1, 1, 1});
    ASSERT_TRUE((SkinningJob{SkinningMethod::linear, palette, {}, slots, weights, positions, normals, out_p, out_n}.run()));
    expect_near(out_n[0], glm::normalize(glm::vec3(-1, 1, 0)));
}

TEST(Skinning, DualQuaternionsEqualLinearOnRigidMotions) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<glm::mat4> palette;
    for (int i = 0; i < 8; ++i) {
        glm::mat4 m = glm::translate(glm::mat4(1.0f), {5 * u(rng), 5 * u(rng), 5 * u(rng)}) *
                      glm::mat4_cast(glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng))));
        palette.push_back(m);
    }
    std::vector<DualQuat> dqs(palette.size());
    ASSERT_TRUE(to_dual_quaternions(palette, dqs));
    const int n = 500;
    std::vector<glm::u16vec4> slots(n);
    std::vector<glm::vec4> weights(n, glm::vec4(1, 0, 0, 0));
    std::vector<glm::vec3> positions(n), normals(n);
    for (int v = 0; v < n; ++v) {
        // Rigid per vertex (one influence, or all four on the same joint): both methods agree.
        std::uint16_t j = std::uint16_t(v % 8);
        slots[v] = v % 2 ? glm::u16vec4(j, 0, 0, 0) : glm::u16vec4(j, j, j, j);
        if (v % 2 == 0) weights[v] = {0.1f, 0.2f, 0.3f, 0.4f};
        positions[v] = {3 * u(rng), 3 * u(rng), 3 * u(rng)};
        normals[v] = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.01f));
    }
    std::vector<glm::vec3> lp(n), ln(n), dp(n), dn(n);
    ASSERT_TRUE((SkinningJob{SkinningMethod::linear, palette, {}, slots, weights, positions, normals, lp, ln}.run()));
    ASSERT_TRUE((SkinningJob{SkinningMethod::dual_quaternion, {}, dqs, slots, weights, positions, normals, dp, dn}.run()));
    for (int v = 0; v < n; ++v) {
        expect_near(lp[v], dp[v], 1e-4f);
        expect_near(ln[v], dn[v], 1e-4f);
    }
    // Two joints, same rigid motion for both: still identical.
    std::vector<glm::mat4> same{palette[3], palette[3]};
    std::vector<DualQuat> same_dq(2);
    to_dual_quaternions(same, same_dq);
    std::vector<glm::u16vec4> two{{0, 1, 0, 0}};
    std::vector<glm::vec4> half{{0.5f, 0.5f, 0, 0}};
    std::vector<glm::vec3> p{{1, 2, 3}}, a(1), b(1);
    SkinningJob{SkinningMethod::linear, same, {}, two, half, p, {}, a, {}}.run();
    SkinningJob{SkinningMethod::dual_quaternion, {}, same_dq, two, half, p, {}, b, {}}.run();
    expect_near(a[0], b[0], 1e-4f);
}

TEST(Skinning, DualQuaternionsKeepVolumeWhereLinearCollapses) {
    // Two joints 180 degrees apart about X, half-half: linear blend collapses the point onto
    // the axis, dual quaternions rotate it by 90 degrees and keep its distance.
    std::vector<glm::mat4> palette{glm::mat4(1.0f), glm::rotate(glm::mat4(1.0f), pi * 0.999f, {1, 0, 0})};
    std::vector<DualQuat> dqs(2);
    to_dual_quaternions(palette, dqs);
    std::vector<glm::u16vec4> slots{{0, 1, 0, 0}};
    std::vector<glm::vec4> weights{{0.5f, 0.5f, 0, 0}};
    std::vector<glm::vec3> p{{0, 1, 0}}, lin(1), dq(1);
    SkinningJob{SkinningMethod::linear, palette, {}, slots, weights, p, {}, lin, {}}.run();
    SkinningJob{SkinningMethod::dual_quaternion, {}, dqs, slots, weights, p, {}, dq, {}}.run();
    EXPECT_LT(glm::length(lin[0]), 0.01f);
    EXPECT_NEAR(glm::length(dq[0]), 1.0f, 1e-4f);
}

// The levels the CPU has (baseline, then AVX2 + FMA and AVX-512 where it has them): the
// skinning tests run each forced, so that every path is covered on a machine that would pick
// only the best.
std::vector<Isa> isa_levels() {
    std::vector<Isa> levels;
    for (Isa isa : {Isa::baseline, Isa::avx2, Isa::avx512})
        if (isa_available(isa)) levels.push_back(isa);
    return levels;
}

// Forcing caps the level: the best the CPU has at or below the one forced.
TEST(Isa, ForcingCapsTheLevelAtWhatTheCpuHas) {
    const Isa best = isa_available(Isa::avx512) ? Isa::avx512 : isa_available(Isa::avx2) ? Isa::avx2 : Isa::baseline;
    EXPECT_TRUE(isa_available(Isa::baseline));
    EXPECT_TRUE(!isa_available(Isa::avx512) || isa_available(Isa::avx2));  // each level includes the ones before
    force_isa(Isa::automatic);
    EXPECT_EQ(active_isa(), best);
    force_isa(Isa::avx512);
    EXPECT_EQ(active_isa(), best);
    force_isa(Isa::avx2);
    EXPECT_EQ(active_isa(), isa_available(Isa::avx2) ? Isa::avx2 : Isa::baseline);
    force_isa(Isa::baseline);
    EXPECT_EQ(active_isa(), Isa::baseline);
    EXPECT_EQ(forced_isa(), Isa::baseline);
    force_isa(Isa::automatic);
    EXPECT_STREQ(isa_name(Isa::avx512), "avx512");
}

// The linear job runs in blocks of 4, 8 or 16 vertices (the tail padded); every size, with
// and without normals, in place or not, must match a vertex-at-a-time reference.
struct SkinningCase {
    std::vector<glm::mat4> palette;
    std::vector<glm::u16vec4> slots;
    std::vector<glm::vec4> weights;
    std::vector<glm::vec3> positions, normals;
};

SkinningCase random_skinning_case(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), s(0.5f, 2.0f), w01(0.0f, 1.0f);
    SkinningCase c;
    // Slots 0..7: rotation, non-uniform scale, translation. 8..11 the same, mirrored.
    for (int i = 0; i < 12; ++i) {
        glm::mat4 m = glm::translate(glm::mat4(1.0f), {5 * u(rng), 5 * u(rng), 5 * u(rng)}) *
                      glm::mat4_cast(glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)))) *
                      glm::scale(glm::mat4(1.0f), {s(rng), s(rng), s(rng)});
        if (i >= 8) m = m * glm::scale(glm::mat4(1.0f), {-1, 1, 1});
        c.palette.push_back(m);
    }
    for (int v = 0; v < n; ++v) {
        // Mirrored and plain joints are not mixed: a half-mirrored blend is near singular and
        // its normal ill-defined.
        const int base = v % 3 == 0 ? 8 : 0, count = v % 3 == 0 ? 4 : 8;
        glm::u16vec4 slot;
        glm::vec4 w;
        for (int i = 0; i < 4; ++i) {
            slot[i] = std::uint16_t(base + int(rng() % unsigned(count)));
            w[i] = v % 5 == 1 && i > 0 ? 0.0f : w01(rng) + 0.05f;  // some vertices on one joint
        }
        if (v % 7 == 3) slot[2] = 999;  // out of range: clamped to slot 11 (a mirrored one)
        if (v % 7 == 3 && base == 0) w[2] = 0.0f;
        c.slots.push_back(slot);
        c.weights.push_back(w / (w.x + w.y + w.z + w.w));
        c.positions.push_back({3 * u(rng), 3 * u(rng), 3 * u(rng)});
        c.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.01f)));
    }
    return c;
}

// One vertex at a time, straight from the definition.
void reference_linear_skinning(const SkinningCase& c, std::vector<glm::vec3>& p, std::vector<glm::vec3>& n) {
    p.resize(c.positions.size());
    n.resize(c.positions.size());
    const std::size_t last = c.palette.size() - 1;
    for (std::size_t v = 0; v < c.positions.size(); ++v) {
        glm::mat4 m(0.0f);
        for (int i = 0; i < 4; ++i) m += c.palette[std::min<std::size_t>(c.slots[v][i], last)] * c.weights[v][i];
        p[v] = glm::vec3(m * glm::vec4(c.positions[v], 1.0f));
        glm::mat3 a(m);
        glm::mat3 cofactor(glm::cross(a[1], a[2]), glm::cross(a[2], a[0]), glm::cross(a[0], a[1]));
        glm::vec3 r = cofactor * c.normals[v];
        n[v] = glm::normalize(r) * (glm::determinant(a) < 0.0f ? -1.0f : 1.0f);
    }
}

// Every level the CPU has, each forced (isa_levels()).
TEST(Skinning, BlockedLinearMatchesTheReferenceAtEverySize) {
    for (Isa isa : isa_levels())
    for (int n : {1, 2, 3, 4, 5, 7, 8, 9, 12, 15, 16, 17, 31, 333}) {
        force_isa(isa);
        ASSERT_EQ(active_isa(), isa);
        SCOPED_TRACE(testing::Message() << "n=" << n << " " << isa_name(isa));
        const SkinningCase c = random_skinning_case(n, unsigned(100 + n));
        std::vector<glm::vec3> ref_p, ref_n;
        reference_linear_skinning(c, ref_p, ref_n);
        std::vector<glm::vec3> out_p(n), out_n(n), only_p(n);
        SkinningJob job{SkinningMethod::linear, c.palette, {}, c.slots, c.weights, c.positions, c.normals, out_p, out_n};
        EXPECT_EQ(job.validate(), n <= 3);  // vertex 3 has an out-of-range slot
        ASSERT_TRUE(job.run());
        ASSERT_TRUE((SkinningJob{SkinningMethod::linear, c.palette, {}, c.slots, c.weights, c.positions, {}, only_p, {}}.run()));
        for (int v = 0; v < n; ++v) {
            SCOPED_TRACE(v);
            expect_near(out_p[v], ref_p[v], 1e-5f * (1.0f + glm::length(ref_p[v])));
            expect_near(out_n[v], ref_n[v], 1e-5f);
            EXPECT_NEAR(glm::length(out_n[v]), 1.0f, 1e-6f);
            EXPECT_EQ(only_p[v], out_p[v]);
        }
        // In place: each block reads all of its input before it writes.
        std::vector<glm::vec3> in_place_p = c.positions, in_place_n = c.normals;
        ASSERT_TRUE((SkinningJob{SkinningMethod::linear, c.palette, {}, c.slots, c.weights, in_place_p, in_place_n,
                                 in_place_p, in_place_n}.run()));
        for (int v = 0; v < n; ++v) {
            EXPECT_EQ(in_place_p[v], out_p[v]);
            EXPECT_EQ(in_place_n[v], out_n[v]);
        }
    }
    force_isa(Isa::automatic);
}

TEST(Skinning, LinearEdgeCases) {
    // No vertices: nothing to do, and nothing read.
    std::vector<glm::mat4> palette{glm::mat4(1.0f)};
    EXPECT_TRUE((SkinningJob{SkinningMethod::linear, palette, {}, {}, {}, {}, {}, {}, {}}.run()));
    // No palette: refused.
    std::vector<glm::u16vec4> slots{{0, 0, 0, 0}};
    std::vector<glm::vec4> weights{{1, 0, 0, 0}};
    std::vector<glm::vec3> p{{1, 2, 3}}, n{{0, 0, 1}}, out_p(1), out_n(1);
    EXPECT_FALSE((SkinningJob{SkinningMethod::linear, {}, {}, slots, weights, p, n, out_p, out_n}.run()));
    // A degenerate blend (all-zero matrix) gives a zero normal, not NaN.
    palette[0] = glm::mat4(0.0f);
    ASSERT_TRUE((SkinningJob{SkinningMethod::linear, palette, {}, slots, weights, p, n, out_p, out_n}.run()));
    EXPECT_EQ(out_n[0], glm::vec3(0.0f));
    EXPECT_EQ(out_p[0], glm::vec3(0.0f));
}

// Normals and tangents are normalised with a reciprocal square root estimate and a Newton
// step, which holds for squared lengths in the normal float range; outside it (a joint scaled
// to almost nothing, or to 1e10) they come out zero, never NaN or infinite. Every level,
// 17 vertices (a full block and a padded one on each).
TEST(Skinning, NormalsOfTinyAndHugeBlendsAreUnitOrZero) {
    constexpr int n = 17;
    for (Isa isa : isa_levels())
    for (float scale : {1e-10f, 1e-6f, 1e-3f, 1.0f, 1e3f, 1e6f, 1e10f}) {
        force_isa(isa);
        SCOPED_TRACE(testing::Message() << "scale " << scale << " " << isa_name(isa));
        const SkinningCase c = random_skinning_case(n, 21);
        std::vector<glm::mat4> palette = c.palette;
        for (glm::mat4& m : palette) m = glm::scale(glm::mat4(1.0f), glm::vec3(scale)) * m;
        SkinningStreams st;
        std::vector<glm::vec4> tangents(n), out_t(n);
        std::vector<glm::vec3> out_p(n), out_n(n);
        for (int v = 0; v < n; ++v)
            tangents[v] = glm::vec4(glm::normalize(glm::cross(c.normals[v], glm::vec3(0.3f, 1.0f, 0.2f))), 1.0f);
        st.vertex_count = n;
        st.joint_slots = &c.slots[0].x;
        st.weights = &c.weights[0].x;
        st.positions = &c.positions[0].x;
        st.normals = &c.normals[0].x;
        st.tangents = &tangents[0].x;
        st.out_positions = &out_p[0].x;
        st.out_normals = &out_n[0].x;
        st.out_tangents = &out_t[0].x;
        ASSERT_TRUE((SkinningJob{SkinningMethod::linear, palette, {}, {}, {}, {}, {}, {}, {}, st}.run()));
        // The cofactor scales with scale^2, its squared length with scale^4: about 1e-40 and
        // 1e40 at the ends, outside floats' normal range, but how far outside depends on the
        // vertex's blend; so each vertex's squared length is worked out (in double) and one
        // within a factor 2 of either end of the range may come out either way. The tangents'
        // squared lengths (scale^2) stay inside it.
        std::vector<glm::vec3> ref_p, ref_n;
        reference_linear_skinning(c, ref_p, ref_n);
        for (int v = 0; v < n; ++v) {
            SCOPED_TRACE(v);
            glm::dmat3 a(0.0);
            for (int i = 0; i < 4; ++i) a += glm::dmat3(glm::mat3(palette[std::min<std::size_t>(c.slots[v][i], 11)])) * double(c.weights[v][i]);
            const glm::dvec3 r = glm::dmat3(glm::cross(a[1], a[2]), glm::cross(a[2], a[0]), glm::cross(a[0], a[1])) * glm::dvec3(c.normals[v]);
            const double len2 = glm::dot(r, r);
            const bool unit_n = len2 >= 2.0 * FLT_MIN && len2 <= 0.5 * FLT_MAX;
            const bool zero_n = len2 < 0.5 * FLT_MIN || len2 > 2.0 * FLT_MAX;
            const glm::vec3 t(out_t[v]);
            if (unit_n || (!zero_n && out_n[v] != glm::vec3(0.0f))) {
                expect_near(out_n[v], ref_n[v], 2e-5f);
                EXPECT_NEAR(glm::length(out_n[v]), 1.0f, 1e-6f);
            } else {
                EXPECT_EQ(out_n[v], glm::vec3(0.0f));
            }
            EXPECT_NEAR(glm::length(t), 1.0f, 1e-6f);
            for (int i = 0; i < 3; ++i) {
                EXPECT_TRUE(std::isfinite(out_n[v][i]));
                EXPECT_TRUE(std::isfinite(t[i]));
            }
        }
    }
    force_isa(Isa::automatic);
}

// Where the palette lies in memory changes nothing: the job copies an unaligned palette of up
// to 128 slots to aligned memory when there are enough vertices (4 a slot) to pay for it, and
// reads any other in place. Palettes at 0, 4, 16 and 48 bytes past a 64-byte boundary, of 12
// and of 200 slots (the last slot used), 1, 47 and 2000 vertices: the same bits every time.
TEST(Skinning, ThePalettesAddressDoesNotChangeTheResult) {
    for (Isa isa : isa_levels())
    for (std::size_t slots : {std::size_t(12), std::size_t(200)})
    for (int n : {1, 47, 2000}) {
        force_isa(isa);
        SCOPED_TRACE(testing::Message() << slots << " slots, n=" << n << " " << isa_name(isa));
        SkinningCase c = random_skinning_case(n, unsigned(n));
        for (std::size_t i = c.palette.size(); i < slots; ++i) c.palette.push_back(c.palette[i % 12]);
        // Slot 999 (out of range) is clamped to the last; make the last a palette of its own.
        c.palette.back() = glm::translate(glm::mat4(1.0f), {0.5f, -2.0f, 1.0f}) * glm::scale(glm::mat4(1.0f), {1.5f, 0.5f, 1.0f});
        for (int v = 0; v < n; v += 3) c.slots[v].y = std::uint16_t(slots - 1);
        std::vector<glm::vec3> first_p, first_n;
        for (std::size_t offset : {0, 4, 16, 48}) {
            SCOPED_TRACE(offset);
            std::vector<unsigned char> storage(slots * sizeof(glm::mat4) + 128);
            unsigned char* base = storage.data() + (64 - reinterpret_cast<std::uintptr_t>(storage.data()) % 64) % 64;
            glm::mat4* at = new (base + offset) glm::mat4[slots];  // glm::mat4 needs 4-byte alignment only
            std::copy(c.palette.begin(), c.palette.end(), at);
            std::vector<glm::vec3> out_p(n), out_n(n);
            ASSERT_TRUE((SkinningJob{SkinningMethod::linear, std::span<const glm::mat4>(at, slots), {}, c.slots,
                                     c.weights, c.positions, c.normals, out_p, out_n}.run()));
            if (offset == 0) {
                first_p = out_p;
                first_n = out_n;
                std::vector<glm::vec3> ref_p, ref_n;
                reference_linear_skinning(c, ref_p, ref_n);
                for (int v = 0; v < n; ++v) {
                    expect_near(out_p[v], ref_p[v], 1e-5f * (1.0f + glm::length(ref_p[v])));
                    expect_near(out_n[v], ref_n[v], 2e-5f);
                }
                continue;
            }
            for (int v = 0; v < n; ++v) {
                EXPECT_EQ(out_p[v], first_p[v]) << v;
                EXPECT_EQ(out_n[v], first_n[v]) << v;
            }
        }
    }
    force_isa(Isa::automatic);
}

// The strided layout: an interleaved vertex (position, normal, tangent with handedness, a
// colour the job must not touch) and an interleaved influence record of 8 slots and weights,
// of which the first `influences` are used. Any count 1..8, every level, against
// a vertex-at-a-time reference.
struct Vertex {
    glm::vec3 position, normal;
    glm::vec4 tangent;
    float colour;
};
struct Influences {
    std::uint16_t slots[8];
    float weights[8];
};

SkinningStreams streams_of(int k, std::vector<Vertex>& in, const std::vector<Influences>& inf, std::vector<Vertex>& out,
                           bool normals, bool tangents) {
    SkinningStreams s;
    s.vertex_count = in.size();
    s.influences = k;
    s.joint_slots = inf[0].slots;
    s.joint_slots_stride = sizeof(Influences);
    s.weights = inf[0].weights;
    s.weights_stride = sizeof(Influences);
    s.positions = &in[0].position.x;
    s.positions_stride = sizeof(Vertex);
    s.out_positions = &out[0].position.x;
    s.out_positions_stride = sizeof(Vertex);
    if (normals) {
        s.normals = &in[0].normal.x;
        s.normals_stride = sizeof(Vertex);
        s.out_normals = &out[0].normal.x;
        s.out_normals_stride = sizeof(Vertex);
    }
    if (tangents) {
        s.tangents = &in[0].tangent.x;
        s.tangents_stride = sizeof(Vertex);
        s.out_tangents = &out[0].tangent.x;
        s.out_tangents_stride = sizeof(Vertex);
    }
    return s;
}

TEST(Skinning, StreamsOfOneToEightInfluencesMatchTheReference) {
    for (Isa isa : isa_levels())
    for (int k = 1; k <= 8; ++k)
    for (int n : {1, 7, 9, 37}) {
        force_isa(isa);
        SCOPED_TRACE(testing::Message() << "k=" << k << " n=" << n << " " << isa_name(isa));
        const SkinningCase c = random_skinning_case(8, 7);  // its palette: plain 0..7, mirrored 8..11
        std::mt19937 rng(unsigned(1000 * k + n));
        std::uniform_real_distribution<float> u(-1.0f, 1.0f), w01(0.05f, 1.0f);
        std::vector<Vertex> in(n), out(n), only_p(n);
        std::vector<Influences> inf(n);
        for (int v = 0; v < n; ++v) {
            const int base = v % 3 == 0 ? 8 : 0, count = v % 3 == 0 ? 4 : 8;
            float total = 0.0f;
            for (int i = 0; i < 8; ++i) {
                inf[v].slots[i] = i < k ? std::uint16_t(base + int(rng() % unsigned(count))) : std::uint16_t(999);
                inf[v].weights[i] = i < k ? w01(rng) : 100.0f;  // unused entries are garbage
                if (i < k) total += inf[v].weights[i];
            }
            for (int i = 0; i < k; ++i) inf[v].weights[i] /= total;
            const glm::vec3 nrm = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.01f));
            const glm::vec3 t = glm::normalize(glm::cross(nrm, glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.3f)));
            in[v] = {{3 * u(rng), 3 * u(rng), 3 * u(rng)}, nrm, glm::vec4(t, v % 2 ? 1.0f : -1.0f), float(v)};
            out[v].colour = only_p[v].colour = -1.0f;
        }
        SkinningJob job{SkinningMethod::linear, c.palette, {}, {}, {}, {}, {}, {}, {}, streams_of(k, in, inf, out, true, true)};
        ASSERT_EQ(job.problem(), nullptr);
        ASSERT_TRUE(job.run());
        SkinningJob positions_only{SkinningMethod::linear, c.palette, {}, {}, {}, {}, {}, {}, {},
                                   streams_of(k, in, inf, only_p, false, false)};
        ASSERT_TRUE(positions_only.run());
        for (int v = 0; v < n; ++v) {
            SCOPED_TRACE(v);
            glm::mat4 m(0.0f);
            for (int i = 0; i < k; ++i) m += c.palette[inf[v].slots[i]] * inf[v].weights[i];
            const glm::mat3 a(m);
            const float sign = glm::determinant(a) < 0.0f ? -1.0f : 1.0f;
            const glm::vec3 p = glm::vec3(m * glm::vec4(in[v].position, 1.0f));
            const glm::vec3 nrm = glm::normalize(glm::transpose(glm::inverse(a)) * in[v].normal);
            const glm::vec3 t = glm::normalize(a * glm::vec3(in[v].tangent));
            expect_near(out[v].position, p, 1e-5f * (1.0f + glm::length(p)));
            expect_near(out[v].normal, nrm, 2e-5f);
            expect_near(glm::vec3(out[v].tangent), t, 2e-5f);
            EXPECT_NEAR(glm::length(out[v].normal), 1.0f, 1e-6f);
            EXPECT_NEAR(glm::length(glm::vec3(out[v].tangent)), 1.0f, 1e-6f);
            EXPECT_EQ(out[v].tangent.w, in[v].tangent.w * sign);
            // The frame's bitangent, w * cross(n', t'), still points along the skinned one.
            const glm::vec3 bitangent = a * (in[v].tangent.w * glm::cross(in[v].normal, glm::vec3(in[v].tangent)));
            EXPECT_GT(glm::dot(out[v].tangent.w * glm::cross(out[v].normal, glm::vec3(out[v].tangent)), bitangent), 0.0f);
            EXPECT_EQ(out[v].colour, -1.0f);  // between the streams: untouched
            EXPECT_EQ(only_p[v].position, out[v].position);
            EXPECT_EQ(only_p[v].normal, glm::vec3(0.0f));
        }
        // In place, through the interleaved buffer itself.
        std::vector<Vertex> same = in;
        ASSERT_TRUE((SkinningJob{SkinningMethod::linear, c.palette, {}, {}, {}, {}, {}, {}, {},
                                 streams_of(k, same, inf, same, true, true)}.run()));
        for (int v = 0; v < n; ++v) {
            EXPECT_EQ(same[v].position, out[v].position);
            EXPECT_EQ(same[v].normal, out[v].normal);
            EXPECT_EQ(same[v].tangent, out[v].tangent);
            EXPECT_EQ(same[v].colour, float(v));
        }
        // Four influences: the same numbers as the span layout.
        if (k == 4) {
            std::vector<glm::u16vec4> slots(n);
            std::vector<glm::vec4> weights(n);
            std::vector<glm::vec3> pos(n), nrm(n), op(n), on(n);
            for (int v = 0; v < n; ++v) {
                slots[v] = {inf[v].slots[0], inf[v].slots[1], inf[v].slots[2], inf[v].slots[3]};
                weights[v] = {inf[v].weights[0], inf[v].weights[1], inf[v].weights[2], inf[v].weights[3]};
                pos[v] = in[v].position;
                nrm[v] = in[v].normal;
            }
            ASSERT_TRUE((SkinningJob{SkinningMethod::linear, c.palette, {}, slots, weights, pos, nrm, op, on}.run()));
            for (int v = 0; v < n; ++v) {
                EXPECT_EQ(op[v], out[v].position);
                EXPECT_EQ(on[v], out[v].normal);
            }
        }
    }
    force_isa(Isa::automatic);
}

// A joint's scale goes through dual-quaternion skinning as a per-axis scale in bind space
// before the rigid motion (DualQuat). Where the palette is exactly that (any rotation times a
// scale along the bind axes, a mirror among them) and the joints blended share their rigid
// motion, linear blend is exact too: the two methods must agree on positions, normals and
// tangents with their handedness.
TEST(Skinning, DualQuaternionsCarryTheJointsScale) {
    const glm::mat4 rigid = glm::translate(glm::mat4(1.0f), {1, -2, 0.5f}) *
                            glm::mat4_cast(glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 2, 3))));
    const glm::vec3 scales[] = {{2, 2, 2}, {0.5f, 1, 3}, {1, 1, -1}, {-2, 0.5f, 1.5f}};
    std::vector<glm::mat4> palette;
    for (const auto& s : scales) palette.push_back(rigid * glm::scale(glm::mat4(1.0f), s));
    std::vector<DualQuat> dqs(palette.size());
    ASSERT_TRUE(to_dual_quaternions(palette, dqs));
    // Gram-Schmidt keeps x's direction and puts a mirror on z: -2 along x is 2 along x turned
    // by 180 degrees about y, then -1.5 along z.
    const glm::vec3 expected[] = {scales[0], scales[1], scales[2], {2, 0.5f, -1.5f}};
    for (std::size_t i = 0; i < palette.size(); ++i) {
        expect_near(dqs[i].scale, expected[i], 1e-5f);
        for (int c = 0; c < 4; ++c) expect_near(glm::vec3(to_matrix(dqs[i])[c]), glm::vec3(palette[i][c]), 1e-5f);
        const DualQuat back = dual_quat_from_rows(to_rows(dqs[i]));
        EXPECT_EQ(back.real, dqs[i].real);
        EXPECT_EQ(back.dual, dqs[i].dual);
        EXPECT_EQ(back.scale, dqs[i].scale);
    }
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const int n = 64;
    std::vector<Vertex> in(n), lin(n), dq(n);
    std::vector<Influences> inf(n);
    for (int v = 0; v < n; ++v) {
        in[v].position = {2 * u(rng), 2 * u(rng), 2 * u(rng)};
        in[v].normal = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.01f));
        // A unit tangent orthogonal to the normal, either handedness.
        const glm::vec3 t = glm::normalize(glm::cross(in[v].normal, glm::vec3(0.3f, 1, -0.2f)));
        in[v].tangent = glm::vec4(t, v % 2 ? 1.0f : -1.0f);
        // One joint (each of the four), or two of the first three blended: those share their
        // rotation (the fourth's negative x scale turns its Gram-Schmidt rotation by 180
        // degrees, which linear blend and dual quaternions rightly blend differently).
        if (v < 32)
            inf[v] = Influences{{std::uint16_t(v % 4)}, {1.0f}};
        else
            inf[v] = Influences{{std::uint16_t(v % 3), std::uint16_t((v + 1) % 3)}, {0.3f, 0.7f}};
    }
    ASSERT_TRUE((SkinningJob{SkinningMethod::linear, palette, {}, {}, {}, {}, {}, {}, {},
                             streams_of(2, in, inf, lin, true, true)}.run()));
    ASSERT_TRUE((SkinningJob{SkinningMethod::dual_quaternion, {}, dqs, {}, {}, {}, {}, {}, {},
                             streams_of(2, in, inf, dq, true, true)}.run()));
    for (int v = 0; v < n; ++v) {
        SCOPED_TRACE(v);
        expect_near(dq[v].position, lin[v].position, 1e-4f);
        expect_near(dq[v].normal, lin[v].normal, 1e-4f);
        expect_near(glm::vec3(dq[v].tangent), glm::vec3(lin[v].tangent), 1e-4f);
        EXPECT_EQ(dq[v].tangent.w, lin[v].tangent.w);
    }
}

// What DualQuat drops and what it survives: shear goes (the rotation and the diagonal of the
// Gram-Schmidt factor stay), and a joint scaled to nothing gives no NaN but every vertex on its
// translation, with a zero normal.
TEST(Skinning, DualQuaternionsDropShearAndSurviveZeroScale) {
    glm::mat4 shear(1.0f);
    shear[1][0] = 0.5f;  // y leans along x
    const glm::mat4 turn = glm::mat4_cast(glm::angleAxis(0.4f, glm::vec3(0, 0, 1)));
    const DualQuat d = to_dual_quaternion(turn * shear);
    expect_near(d.scale, glm::vec3(1.0f), 1e-5f);
    EXPECT_NEAR(std::abs(glm::dot(d.real, glm::angleAxis(0.4f, glm::vec3(0, 0, 1)))), 1.0f, 1e-6f);

    const glm::mat4 gone = glm::translate(glm::mat4(1.0f), {3, 4, 5}) * glm::scale(glm::mat4(1.0f), glm::vec3(0.0f));
    std::vector<DualQuat> dqs{to_dual_quaternion(gone)};
    expect_near(dqs[0].scale, glm::vec3(0.0f));
    std::vector<glm::u16vec4> slots{{0, 0, 0, 0}};
    std::vector<glm::vec4> weights{{1, 0, 0, 0}};
    std::vector<glm::vec3> p{{1, 2, 3}}, n{{0, 1, 0}}, out_p(1), out_n(1);
    ASSERT_TRUE((SkinningJob{SkinningMethod::dual_quaternion, {}, dqs, slots, weights, p, n, out_p, out_n}.run()));
    expect_near(out_p[0], {3, 4, 5});
    EXPECT_EQ(out_n[0], glm::vec3(0.0f));
}

TEST(Skinning, AMirrorFlipsTheTangentHandedness) {
    // Mirror in x: n = z, t = x, w = +1 (bitangent y). Skinned: n' = z, t' = -x, and the
    // bitangent stays y = w' * cross(z, -x), so w' = -1.
    std::vector<glm::mat4> palette{glm::scale(glm::mat4(1.0f), {-1, 1, 1})};
    std::vector<DualQuat> dqs(1);
    std::vector<Vertex> in{{{1, 2, 3}, {0, 0, 1}, {1, 0, 0, 1}, 0.0f}}, out(1);
    std::vector<Influences> inf(1, Influences{{0}, {1.0f}});
    ASSERT_TRUE((SkinningJob{SkinningMethod::linear, palette, {}, {}, {}, {}, {}, {}, {},
                             streams_of(1, in, inf, out, true, true)}.run()));
    expect_near(out[0].position, {-1, 2, 3});
    expect_near(out[0].normal, {0, 0, 1});
    expect_near(glm::vec3(out[0].tangent), {-1, 0, 0});
    EXPECT_EQ(out[0].tangent.w, -1.0f);
    // Dual quaternions are rigid: the handedness is kept.
    palette[0] = glm::rotate(glm::mat4(1.0f), pi / 2, {0, 0, 1});
    ASSERT_TRUE(to_dual_quaternions(palette, dqs));
    ASSERT_TRUE((SkinningJob{SkinningMethod::dual_quaternion, {}, dqs, {}, {}, {}, {}, {}, {},
                             streams_of(1, in, inf, out, true, true)}.run()));
    expect_near(out[0].position, {-2, 1, 3});
    expect_near(glm::vec3(out[0].tangent), {0, 1, 0});
    EXPECT_EQ(out[0].tangent.w, 1.0f);
}

#if defined(__linux__)
// `bytes` that end where an inaccessible page starts: a read or write past them faults.
class GuardedBytes {
public:
    explicit GuardedBytes(std::size_t bytes) : bytes_(bytes) {
        const std::size_t page = std::size_t(sysconf(_SC_PAGESIZE));
        mapped_ = (bytes + page - 1) / page * page + page;
        base_ = static_cast<unsigned char*>(mmap(nullptr, mapped_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
        if (base_ == MAP_FAILED) throw std::runtime_error("mmap failed");
        mprotect(base_ + mapped_ - page, page, PROT_NONE);
    }
    ~GuardedBytes() { munmap(base_, mapped_); }
    GuardedBytes(const GuardedBytes&) = delete;
    GuardedBytes& operator=(const GuardedBytes&) = delete;
    template <class T>
    T* end_aligned() const {  // bytes_ of T that end at the guard page
        return reinterpret_cast<T*>(base_ + mapped_ - std::size_t(sysconf(_SC_PAGESIZE)) - bytes_);
    }

private:
    std::size_t bytes_, mapped_;
    unsigned char* base_;
};

// No path reads or writes past the last vertex's elements (a block's tail repeats the last
// vertex): every stream, inputs and outputs, ends at an inaccessible page, packed and strided
// (tangents), 1 to 8 influences, every level and every tail length of the widest block.
TEST(Skinning, NoPathTouchesMemoryPastTheStreams) {
    const SkinningCase c = random_skinning_case(40, 5);
    for (Isa isa : isa_levels())
    for (int k : {1, 4, 5, 8})
    for (bool tangents : {false, true})
    for (int n : {1, 2, 3, 5, 7, 9, 15, 16, 17, 23, 31, 33, 40}) {
        force_isa(isa);
        SCOPED_TRACE(testing::Message() << isa_name(isa) << " k=" << k << (tangents ? " tangents" : "") << " n=" << n);
        const std::size_t vn = std::size_t(n), kn = std::size_t(k) * vn;
        GuardedBytes slots(2 * kn), weights(4 * kn), pos(12 * vn), nrm(12 * vn), tan(16 * vn), out_p(12 * vn),
            out_n(12 * vn), out_t(16 * vn);
        SkinningStreams st;
        st.vertex_count = vn;
        st.influences = k;
        st.joint_slots = slots.end_aligned<std::uint16_t>();
        st.weights = weights.end_aligned<float>();
        st.positions = pos.end_aligned<float>();
        st.normals = nrm.end_aligned<float>();
        st.out_positions = out_p.end_aligned<float>();
        st.out_normals = out_n.end_aligned<float>();
        if (tangents) {
            st.tangents = tan.end_aligned<float>();
            st.out_tangents = out_t.end_aligned<float>();
        }
        for (int v = 0; v < n; ++v) {
            for (int i = 0; i < k; ++i) {
                slots.end_aligned<std::uint16_t>()[k * v + i] = c.slots[v][i % 4];
                weights.end_aligned<float>()[k * v + i] = c.weights[v][i % 4] * 4.0f / float(k < 4 ? 4 : 8);
            }
            std::memcpy(pos.end_aligned<float>() + 3 * v, &c.positions[v], 12);
            std::memcpy(nrm.end_aligned<float>() + 3 * v, &c.normals[v], 12);
            const glm::vec4 t(glm::normalize(glm::cross(c.normals[v], glm::vec3(0.3f, 1.0f, 0.2f))), 1.0f);
            std::memcpy(tan.end_aligned<float>() + 4 * v, &t, 16);
        }
        ASSERT_TRUE((SkinningJob{SkinningMethod::linear, c.palette, {}, {}, {}, {}, {}, {}, {}, st}.run()));
        for (int v = 0; v < n; ++v) EXPECT_NEAR(glm::length(glm::make_vec3(out_n.end_aligned<float>() + 3 * v)), 1.0f, 1e-5f) << v;
    }
    force_isa(Isa::automatic);
}
#endif

TEST(Skinning, BadStreamsAreOneClearError) {
    std::vector<glm::mat4> palette{glm::mat4(1.0f)};
    std::vector<Vertex> in(3), out(3);
    std::vector<Influences> inf(3, Influences{{0}, {1.0f}});
    for (auto& v : out) v.position = glm::vec3(7.0f);
    auto refused = [&](SkinningStreams s, const char* what) {
        SCOPED_TRACE(what);
        const SkinningJob job{SkinningMethod::linear, palette, {}, {}, {}, {}, {}, {}, {}, s};
        ASSERT_NE(job.problem(), nullptr);
        EXPECT_NE(std::string(job.problem()).find(what), std::string::npos) << job.problem();
        EXPECT_FALSE(job.validate());
        EXPECT_FALSE(job.run());
        for (auto& v : out) EXPECT_EQ(v.position, glm::vec3(7.0f));  // untouched
    };
    const SkinningStreams good = streams_of(4, in, inf, out, true, true);
    ASSERT_EQ((SkinningJob{SkinningMethod::linear, palette, {}, {}, {}, {}, {}, {}, {}, good}.problem()), nullptr);
    SkinningStreams s = good;
    s.influences = 0;
    refused(s, "influences must be 1 to 8");
    s.influences = 9;
    refused(s, "influences must be 1 to 8");
    s = good;
    s.joint_slots_stride = 6;  // 3 slots, 4 needed
    refused(s, "joint_slots_stride");
    s = good;
    s.weights_stride = 12;
    refused(s, "weights_stride");
    s = good;
    s.out_positions_stride = 8;
    refused(s, "positions stride");
    s = good;
    s.normals_stride = 4;
    refused(s, "normals stride");
    s = good;
    s.tangents_stride = 12;
    refused(s, "tangents stride");
    s = good;
    s.normals = nullptr;
    refused(s, "tangents need normals");
    s = good;
    s.out_positions = nullptr;
    refused(s, "out_positions is missing");
    s = good;
    inf[1].slots[2] = 1;  // outside the one-entry palette: validate() says so, run() clamps
    const SkinningJob clamped{SkinningMethod::linear, palette, {}, {}, {}, {}, {}, {}, {}, s};
    ASSERT_NE(clamped.problem(), nullptr);
    EXPECT_NE(std::string(clamped.problem()).find("outside the palette"), std::string::npos);
    EXPECT_TRUE(clamped.run());
    // The span layout says what is wrong too.
    std::vector<glm::u16vec4> slots(1);
    std::vector<glm::vec4> weights(1, glm::vec4(1, 0, 0, 0));
    std::vector<glm::vec3> p(2), op(2);
    EXPECT_NE(std::string((SkinningJob{SkinningMethod::linear, palette, {}, slots, weights, p, {}, op, {}}.problem())),
              "");
    EXPECT_FALSE((SkinningJob{SkinningMethod::linear, {}, {}, slots, weights, p, {}, op, {}}.run()));
}

TEST(ModelPose, BindPoseOfAHandBuiltModel) {
    // Two joints; a mesh with one vertex on each and one vertex split half-half.
    Transform root{};
    Transform arm{{0, 1, 0}, glm::quat(1, 0, 0, 0), {1, 1, 1}};
    Model model;
    model.skeleton = Skeleton({"root", "arm"}, {-1, 0}, {root, arm});
    SkinnedMesh mesh;
    mesh.positions = {{0, 0, 0}, {0, 2, 0}, {1, 1, 0}};
    mesh.normals.assign(3, {0, 0, 1});
    mesh.uvs.assign(3, {0, 0});
    mesh.joint_slots = {{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}};
    mesh.weights = {{1, 0, 0, 0}, {1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}};
    mesh.indices = {0, 1, 2};
    mesh.joints = {0, 1};
    mesh.inverse_bind = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), {0, -1, 0})};
    model.meshes.push_back(mesh);
    Clip clip("bend", 1.0f, 2);
    std::vector<float> times{0.0f, 1.0f};
    std::vector<glm::quat> rotations{glm::quat(1, 0, 0, 0), axis_angle(90, {0, 0, 1})};
    clip.set_rotation(1, times, rotations);
    model.clips.push_back(clip);

    auto bind = pose_model(model, -1, 0.0f);
    for (int v = 0; v < 3; ++v) expect_near(bind[0].positions[v], mesh.positions[v]);
    auto bent = pose_model(model, 0, 0.5f, SkinningMethod::linear, Wrap::clamp);
    // Arm rotated 45 degrees at (0,1,0): (0,2,0) -> (0,1,0) + R45 (0,1,0).
    expect_near(bent[0].positions[1], glm::vec3(0, 1, 0) + axis_angle(45, {0, 0, 1}) * glm::vec3(0, 1, 0));
    EXPECT_THROW(pose_model(model, 3, 0.0f), sinew::Error);
}
