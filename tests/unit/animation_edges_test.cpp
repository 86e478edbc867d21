// Degenerate and out-of-range input to the animation jobs: each case here once crashed, hung,
// read out of bounds or returned NaN, and now gets a clear refusal or a finite answer.
#include <sinew/animation/aim_ik.hpp>
#include <sinew/animation/blending.hpp>
#include <sinew/animation/compressed_clip.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/animation/foot_placement.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/retarget.hpp>
#include <sinew/animation/root_motion.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/track_triggering.hpp>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <vector>

namespace {

using namespace sinew::animation;

bool finite(const Transform& t) {
    for (int c = 0; c < 3; ++c)
        if (!std::isfinite(t.translation[c]) || !std::isfinite(t.scale[c])) return false;
    return std::isfinite(t.rotation.x) && std::isfinite(t.rotation.y) && std::isfinite(t.rotation.z) &&
           std::isfinite(t.rotation.w);
}

TEST(AnimationEdges, ErrorOfAClipWithoutJointsIsZero) {
    const Skeleton skeleton;
    const Clip clip("empty", 1.0f, 0);
    const ClipError e = measure_clip_error(clip, compress_clip(clip, skeleton), skeleton);
    EXPECT_EQ(e.max, 0.0f);
    EXPECT_EQ(e.p99, 0.0f);
    EXPECT_EQ(e.samples, 0u);
}

TEST(AnimationEdges, ClipRefusesMoreJointsThanASkeletonAndJointsOutsideIt) {
    // joint_count * 3 wrapped to 2 headers once, so set_scale(5) wrote past them.
    EXPECT_THROW(Clip("huge", 1.0f, std::size_t(0x5555555555555556ull)), sinew::Error);
    EXPECT_THROW(Clip("many", 1.0f, Skeleton::max_joints + 1), sinew::Error);
    const Clip clip("two", 1.0f, 2);
    EXPECT_NO_THROW(clip.translation(1));
    EXPECT_THROW(clip.translation(2), sinew::Error);
    EXPECT_THROW(clip.rotation(7), sinew::Error);
    EXPECT_THROW(clip.scale(2), sinew::Error);
}

TEST(AnimationEdges, RootMotionRefusesTimesBeyond2To53LoopsInsteadOfLoopingForever) {
    const MotionTrack track("m", 1.0f, {0.0f, 1.0f}, {glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f)}, {0.0f, 0.0f});
    Motion out;
    EXPECT_FALSE((RootMotionJob{&track, 0.0, 1e300, Wrap::loop, &out}.validate()));
    EXPECT_FALSE((RootMotionJob{&track, -1e300, 0.0, Wrap::loop, &out}.run()));
    EXPECT_TRUE((RootMotionJob{&track, 0.0, 1e300, Wrap::clamp, &out}.run()));  // clamped: one cycle's
    EXPECT_TRUE((RootMotionJob{&track, 0.0, 1e6, Wrap::loop, &out}.run()));
    EXPECT_NEAR(out.translation.x, 1e6f, 1.0f);
    EXPECT_EQ(track.at(1e300).translation.x, 0.0f);  // as a time that is not finite
    EXPECT_NEAR(track.at(2.5).translation.x, 2.5f, 1e-5f);
}

TEST(AnimationEdges, TriggeringRefusesTimesBeyond2To53Loops) {
    const FloatTrack contact("contact", {0.0f, 0.5f, 1.0f}, {0.0f, 1.0f, 0.0f});
    TrackEdge edges[4];
    std::size_t count = 0;
    bool truncated = false;
    // Cast to a 64-bit cycle count, 1e30 came out negative: no edges and nothing truncated.
    EXPECT_FALSE((TrackTriggeringJob{&contact, 1.0f, Wrap::loop, 0.0f, 1e30f, 0.5f, edges, &count, &truncated}.validate()));
    EXPECT_FALSE((TrackTriggeringJob{&contact, 1.0f, Wrap::loop, -1e30f, 0.0f, 0.5f, edges, &count}.run()));
    ASSERT_TRUE((TrackTriggeringJob{&contact, 1.0f, Wrap::loop, 0.0f, 1e6f, 0.5f, edges, &count, &truncated}.run()));
    EXPECT_EQ(count, 4u);
    EXPECT_TRUE(truncated);
    EXPECT_TRUE((TrackTriggeringJob{&contact, 1.0f, Wrap::clamp, 0.0f, 1e30f, 0.5f, edges, &count}.run()));
}

// A leg whose target overflows (ground and reference 6e38 apart) and one whose ankle matrix is
// not finite: refused, or the leg left as it was, never uninitialised corrections.
TEST(AnimationEdges, FootPlacementNeverAppliesCorrectionsTheIkRefused) {
    const Skeleton skeleton({"pelvis", "hip", "knee", "ankle"}, {-1, 0, 1, 2},
                            {Transform{glm::vec3(0, 1, 0)}, Transform{glm::vec3(0.1f, -0.1f, 0)},
                             Transform{glm::vec3(0, -0.45f, 0.02f)}, Transform{glm::vec3(0, -0.45f, -0.02f)}});
    Pose locals(skeleton);
    std::vector<glm::mat4> models(skeleton.size());
    ASSERT_TRUE((LocalToModelJob{&skeleton, locals.joints, models}.run()));
    LegChain leg{1, 2, 3, glm::vec3(1, 0, 0), 3e38f};
    FootPlacementJob job;
    job.skeleton = &skeleton;
    job.pelvis = 0;
    job.legs = std::span<const LegChain>(&leg, 1);
    job.reference_ground = -3e38f;
    job.locals = locals.joints;
    job.models = models;
    EXPECT_FALSE(job.validate());

    leg.ground = 0.05f;
    job.reference_ground = 0.0f;
    models[3][3] = glm::vec4(NAN, 0.0f, 0.0f, 1.0f);  // the ankle: the IK refuses its target
    bool reached = true;
    job.reached = &reached;
    ASSERT_TRUE(job.run());
    EXPECT_FALSE(reached);
    for (std::size_t j = 1; j < 3; ++j) {  // hip and knee untouched
        EXPECT_EQ(locals.joints[j].rotation, skeleton.rest()[j].rotation) << j;
        EXPECT_TRUE(finite(locals.joints[j])) << j;
    }
}

TEST(AnimationEdges, CompressedCubicRotationThroughZeroIsTheIdentityAsInTheClip) {
    // Keys q and -q (one rotation) with zero tangents: the Hermite curve passes through 0.
    const Skeleton skeleton({"root"}, {-1}, {Transform{}});
    Clip clip("spin", 1.0f, 1);
    const float times[] = {0.0f, 1.0f};
    const glm::quat zero(0, 0, 0, 0), q(1, 0, 0, 0), minus_q(-1, 0, 0, 0);
    const glm::quat values[] = {zero, q, zero, zero, minus_q, zero};
    clip.set_rotation(0, times, values, Interpolation::cubic);
    for (const bool lossless : {false, true}) {
        CompressionSettings settings;
        settings.lossless = lossless;
        const CompressedClip compressed = compress_clip(clip, skeleton, settings);
        SamplingContext a(clip), b(compressed);
        Transform from_clip[1], from_runtime[1];
        ASSERT_TRUE((SamplingJob{&clip, 0.5f, Wrap::clamp, &a, skeleton.rest(), from_clip}.run()));
        ASSERT_TRUE((SamplingJob{nullptr, 0.5f, Wrap::clamp, &b, skeleton.rest(), from_runtime, &compressed}.run()));
        EXPECT_TRUE(finite(from_runtime[0]));
        EXPECT_EQ(from_runtime[0].rotation, from_clip[0].rotation);
        EXPECT_EQ(measure_clip_error(clip, compressed, skeleton).max, 0.0f);
    }
}

TEST(AnimationEdges, BlendsWithNoWeightOrNaNStayFinite) {
    Transform rest[1], pose[1], out[1];
    pose[0].translation = glm::vec3(1.0f);
    const float masked[] = {0.0f};
    const BlendLayer layer{pose, 1.0f, masked};
    BlendingJob blend;
    blend.layers = std::span<const BlendLayer>(&layer, 1);
    blend.rest = rest;
    blend.output = out;
    blend.threshold = 0.0f;  // 0 / 0 once
    ASSERT_TRUE(blend.run());
    EXPECT_TRUE(finite(out[0]));
    EXPECT_EQ(out[0].translation, rest[0].translation);

    const AdditiveLayer additive{pose, rest, NAN, {}};
    blend.layers = {};
    blend.additive = std::span<const AdditiveLayer>(&additive, 1);
    blend.threshold = 1e-4f;
    ASSERT_TRUE(blend.run());
    EXPECT_TRUE(finite(out[0]));

    EXPECT_EQ(crossfade_weight(NAN, 1.0f), 0.0f);
    Transform to[1];
    to[0].translation = glm::vec3(1.0f);
    ASSERT_TRUE((CrossFadeJob{rest, to, NAN, 1.0f, out}.run()));
    EXPECT_TRUE(finite(out[0]));

    const Motion motion{glm::vec3(1.0f), 0.5f};
    Motion blended{glm::vec3(5.0f), 5.0f};
    const float none[] = {0.0f};
    ASSERT_TRUE((MotionBlendJob{std::span<const Motion>(&motion, 1), none, &blended, 0.0f}.run()));
    EXPECT_EQ(blended.translation, glm::vec3(0.0f));
    EXPECT_EQ(blended.yaw, 0.0f);
}

TEST(AnimationEdges, RetargetRefusesAJointScaledToNothingAndSampleRatesPastAMillionKeys) {
    const Skeleton source({"hips", "leg"}, {-1, 0}, {Transform{glm::vec3(0, 1, 0)}, Transform{glm::vec3(0, -1, 0)}});
    Transform flat;
    flat.scale = glm::vec3(0.0f);
    const Skeleton target({"root", "hips", "leg"}, {-1, 0, 1},
                          {flat, Transform{glm::vec3(0, 1, 0)}, Transform{glm::vec3(0, -1, 0)}});
    const JointMap map{{{"hips", "hips"}, {"leg", "leg"}}};
    EXPECT_THROW(Retargeter(source, target, map), sinew::Error);

    const Retargeter same(source, source, map);
    const Clip clip("idle", 1.0f, 2);
    RetargetClipOptions options;
    options.sample_rate = 1e30f;  // once an out-of-range conversion, quietly 4 keys
    EXPECT_THROW(retarget_clip(same, clip, options), sinew::Error);
    options.sample_rate = 1e7f;
    EXPECT_THROW(retarget_clip(same, clip, options), sinew::Error);
    options.sample_rate = 30.0f;
    EXPECT_EQ(retarget_clip(same, clip, options).rotation(0).size(), 31u);
}

TEST(AnimationEdges, AimChainRefusesAJointItCannotInvertBeforeTurningAny) {
    Transform neck{glm::vec3(0, 0.5f, 0)};
    neck.scale = glm::vec3(0.0f);
    const Skeleton skeleton({"spine", "neck", "head"}, {-1, 0, 1}, {Transform{}, neck, Transform{glm::vec3(0, 0.2f, 0)}});
    Pose locals(skeleton);
    std::vector<glm::mat4> models(skeleton.size());
    ASSERT_TRUE((LocalToModelJob{&skeleton, locals.joints, models}.run()));
    const std::int32_t chain[] = {0, 1, 2};
    const float weights[] = {0.5f, 0.5f, 1.0f};
    AimChainJob job;
    job.skeleton = &skeleton;
    job.joints = chain;
    job.weights = weights;
    job.target = glm::vec3(3, 1, 0);
    job.locals = locals.joints;
    job.models = models;
    EXPECT_NE(job.problem(), nullptr);
    EXPECT_FALSE(job.run());
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(locals.joints[j].rotation, skeleton.rest()[j].rotation) << j;
}

TEST(AnimationEdges, SamplingARuntimeClipInPlaceKeepsTheRestRotations) {
    std::vector<Transform> rest(4);
    for (int j = 0; j < 4; ++j) {
        rest[std::size_t(j)].translation = glm::vec3(0, 0.3f * float(j), 0);
        rest[std::size_t(j)].rotation = glm::angleAxis(0.5f + float(j), glm::normalize(glm::vec3(1, 2, 3)));
    }
    const Skeleton skeleton({"a", "b", "c", "d"}, {-1, 0, 1, 2}, rest);
    Clip clip("move", 1.0f, 4);
    std::vector<float> times;
    std::vector<glm::vec3> moves;
    for (int k = 0; k <= 30; ++k) {
        times.push_back(float(k) / 30.0f);
        moves.push_back(glm::vec3(std::sin(0.3f * float(k)), 0.1f * float(k), 0.0f));
    }
    clip.set_translation(0, times, moves);  // every rotation at rest: the lanes path's rest copies
    const CompressedClip compressed = compress_clip(clip, skeleton);
    ASSERT_NE(compressed.groups()[0], CompressedClip::general_group);
    SamplingContext apart(compressed), in_place(compressed);
    Pose separate(skeleton), same(skeleton);
    ASSERT_TRUE((SamplingJob{nullptr, 0.37f, Wrap::clamp, &apart, skeleton.rest(), separate.joints, &compressed}.run()));
    ASSERT_TRUE((SamplingJob{nullptr, 0.37f, Wrap::clamp, &in_place, same.joints, same.joints, &compressed}.run()));
    for (std::size_t j = 0; j < 4; ++j) {
        EXPECT_EQ(same.joints[j].rotation, separate.joints[j].rotation) << j;
        EXPECT_EQ(same.joints[j].translation, separate.joints[j].translation) << j;
    }
}

TEST(AnimationEdges, PoseModelChecksTheWideInfluenceArrays) {
    Model model;
    model.skeleton = Skeleton({"root"}, {-1}, {Transform{}});
    SkinnedMesh mesh;
    mesh.name = "body";
    mesh.joints = {0};
    mesh.inverse_bind = {glm::mat4(1.0f)};
    mesh.positions.assign(3, glm::vec3(1.0f));
    mesh.normals.assign(3, glm::vec3(0, 1, 0));
    mesh.uvs.assign(3, glm::vec2(0.0f));
    mesh.joint_slots.assign(3, glm::u16vec4(0));
    mesh.weights.assign(3, glm::vec4(1, 0, 0, 0));
    mesh.wide_influences = 5;
    mesh.wide_joint_slots.assign(5, 0);  // one vertex's worth, for 3 vertices
    mesh.wide_weights.assign(5, 0.2f);
    model.meshes.push_back(mesh);
    EXPECT_THROW(pose_model(model, -1, 0.0f), sinew::Error);
    model.meshes[0].wide_joint_slots.assign(15, 0);
    model.meshes[0].wide_weights.assign(15, 0.2f);
    const auto posed = pose_model(model, -1, 0.0f);
    ASSERT_EQ(posed.size(), 1u);
    EXPECT_EQ(posed[0].positions[2], glm::vec3(1.0f));

    Model empty = model;  // no vertices, 5 influences: nothing to skin, nothing read
    empty.meshes[0].positions.clear();
    empty.meshes[0].normals.clear();
    empty.meshes[0].uvs.clear();
    empty.meshes[0].joint_slots.clear();
    empty.meshes[0].weights.clear();
    empty.meshes[0].wide_joint_slots.clear();
    empty.meshes[0].wide_weights.clear();
    EXPECT_TRUE(pose_model(empty, -1, 0.0f)[0].positions.empty());
}

}  // namespace
