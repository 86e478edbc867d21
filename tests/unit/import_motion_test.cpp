// Issue 14 on real files: two-bone IK on BCN_Epileptic.X's legs and on an FBX arm
// (animation_with_skeleton.fbx's three-bone chain), aim down BCN's spine and neck, root motion
// extracted from BCN's pelvis. The files' own poses, scales and bone axes, not a hand-built rig.
#include "motion_helpers.hpp"

#include <sinew/animation/root_motion.hpp>
#include <sinew/import/load.hpp>

#include <gtest/gtest.h>

#include <random>
#include <string>

using namespace sinew;
using namespace motion_test;

namespace {

const std::string files = SINEW_ASSIMP_MODELS;

const animation::Model& bcn() {
    static const animation::Model model = import::load(files + "/X/BCN_Epileptic.X");
    return model;
}

std::int32_t find(const animation::Model& model, const char* name) {
    const auto j = model.skeleton.find(name);
    EXPECT_GE(j, 0) << name;
    return j;
}

// Random reachable targets for a chain at several times of the file's clip: each one reached
// within 1e-4 of the chain length, bone lengths kept to 1e-5 of it, the knee or elbow on the
// pole's side; and a target out of reach straightens the chain toward it.
void check_chain(const animation::Model& model, const char* start_name, const char* middle_name, const char* end_name) {
    const auto start = find(model, start_name), middle = find(model, middle_name), end = find(model, end_name);
    ASSERT_TRUE(start >= 0 && middle >= 0 && end >= 0);
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), reach(0.3f, 0.97f);
    const float duration = model.clips.empty() ? 0.0f : model.clips[0].duration();
    for (float fraction : {0.0f, 0.35f, 0.8f}) {
        const Posed rest = pose(model, model.clips.empty() ? -1 : 0, fraction * duration);
        const glm::vec3 s = rest.position(start), m = rest.position(middle), e = rest.position(end);
        const float upper = glm::length(m - s), lower = glm::length(e - m), chain = upper + lower;
        ASSERT_GT(upper, 0.0f);
        ASSERT_GT(lower, 0.0f);
        const glm::vec3 axis = bend_axis(rest, start, middle, end);
        for (int i = 0; i < 25; ++i) {
            Posed p = rest;
            const glm::vec3 dir = glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) + 1e-3f);
            const float min = std::abs(upper - lower) / chain;
            const glm::vec3 target = s + dir * (chain * std::max(reach(rng), min + 0.05f));
            const glm::vec3 pole = glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) + 1e-3f);
            const auto r = solve(p, start, middle, end, target, pole, axis);
            EXPECT_TRUE(r.reached) << model.source << " " << end_name << " target " << i;
            EXPECT_LE(glm::length(p.position(end) - target), 1e-4f * chain) << model.source << " " << end_name;
            EXPECT_LE(std::abs(glm::length(p.position(middle) - p.position(start)) - upper), 1e-5f * chain);
            EXPECT_LE(std::abs(glm::length(p.position(end) - p.position(middle)) - lower), 1e-5f * chain);
            EXPECT_LT(hinge_side(p, start, middle, end, axis), 1e-3f) << "folded backwards, target " << i;
            const glm::vec3 line = glm::normalize(target - s);
            const glm::vec3 bend = p.position(middle) - s;
            const glm::vec3 across = bend - line * glm::dot(bend, line), pole_across = pole - line * glm::dot(pole, line);
            if (glm::length(pole_across) > 0.1f && glm::length(across) > 1e-3f * chain) {
                EXPECT_LT(angle_between(across, pole_across), 2e-3f) << "bend plane, target " << i;
            }
        }
        Posed p = rest;
        const glm::vec3 far = s + glm::normalize(e - s + glm::vec3(0.1f * chain)) * (3.0f * chain);
        const auto r = solve(p, start, middle, end, far, {0, 0, 1}, axis);
        EXPECT_FALSE(r.reached);
        EXPECT_NEAR(glm::length(p.position(end) - s), chain, 1e-5f * chain);
        EXPECT_LT(angle_between(p.position(end) - s, far - s), 1e-4f);
    }
}

}  // namespace

TEST(ImportTwoBoneIK, BcnEpilepticLegs) {
    check_chain(bcn(), "B_Hip_Left", "B_Knee_Left", "B_Ankle_Left");
    check_chain(bcn(), "B_Hip_Right", "B_Knee_Right", "B_Ankle_Right");
}

TEST(ImportTwoBoneIK, BcnEpilepticArmAcrossAClavicle) {
    // The clavicle sits between the shoulder and the chain: start is not the middle's parent.
    check_chain(bcn(), "B_Clavicle_Left", "B_ForeArm_Left", "B_Hand_Left");
}

TEST(ImportTwoBoneIK, FbxArm) {
    const animation::Model model = import::load(files + "/FBX/animation_with_skeleton.fbx");
    check_chain(model, "Bone.007", "Bone.008", "Bone.009");
}

TEST(ImportAimIK, BcnEpilepticSpineNeckAndHead) {
    const animation::Model& model = bcn();
    const std::vector<std::int32_t> chain{find(model, "B_Spine3"), find(model, "B_Spine4"), find(model, "B_Neck")};
    const std::vector<float> weights{0.25f, 0.4f, 1.0f};
    const Posed rest = pose(model, 0, 1.1f);
    const auto neck = chain.back();
    const glm::vec3 n = rest.position(neck);
    const float size = glm::length(n - rest.position(chain[0]));
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    // The "eyes": a point and an axis of the neck joint's own space.
    const glm::vec3 eyes(0.1f * size, 0.2f * size, 0.0f), forward(0, 0, 1), up(0, 1, 0);
    for (int i = 0; i < 20; ++i) {
        Posed p = rest;
        const glm::vec3 target = n + glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) + 1e-3f) * (5.0f * size);
        bool reached = false;
        animation::AimChainJob job{&model.skeleton, chain, weights, target, forward, eyes, up, {0, 1, 0}, 0.0f,
                                   p.locals, p.models, &reached};
        ASSERT_TRUE(job.run()) << job.problem();
        EXPECT_TRUE(reached);
        const glm::mat4& m = p.models[std::size_t(neck)];
        const glm::vec3 from(m * glm::vec4(eyes, 1.0f));
        EXPECT_LT(angle_between(glm::mat3(m) * forward, target - from), 1e-4f) << "target " << i;
    }
}

TEST(ImportRootMotion, BcnPelvisTravelLeavesTheFileSPoseInTheWorldUnchanged) {
    animation::Model model = import::load(files + "/X/BCN_Epileptic.X");
    const auto pelvis = find(model, "B_Root_Pelvis_L");
    const animation::Clip original = model.clips[0];
    animation::Clip& clip = model.clips[0];
    const animation::MotionTrack track = animation::extract_root_motion(clip, model.skeleton, "B_Root_Pelvis_L");
    const float size = glm::length(pose(model, 0, 0.0f).position(find(model, "B_Ankle_Left")) -
                                   pose(model, 0, 0.0f).position(find(model, "B_Spine4")));
    const auto keys = original.translation(std::size_t(pelvis)).times;
    ASSERT_GT(keys.size(), 2u);
    animation::Model before = model;
    before.clips[0] = original;
    for (float t : keys) {
        const Posed a = pose(before, 0, t), b = pose(model, 0, t);
        const glm::mat4 moved = animation::to_matrix(track.sample(t));
        // Every joint below the pelvis lands where it was: motion times the clip's new pose.
        for (std::size_t j = 0; j < a.models.size(); ++j) {
            if (!animation::is_ancestor(model.skeleton, pelvis, std::int32_t(j))) continue;
            const glm::vec3 was(a.models[j][3]), is(moved * b.models[j][3]);
            ASSERT_LE(glm::length(was - is), 1e-4f * size) << model.skeleton.name(j) << " at " << t;
        }
        // The pelvis keeps its height and stays over its starting point.
        const glm::vec3 start = pose(before, 0, 0.0f).position(pelvis);
        EXPECT_NEAR(b.position(pelvis).x, start.x, 1e-4f * size);
        EXPECT_NEAR(b.position(pelvis).z, start.z, 1e-4f * size);
        EXPECT_NEAR(b.position(pelvis).y, a.position(pelvis).y, 1e-4f * size);
    }
}
