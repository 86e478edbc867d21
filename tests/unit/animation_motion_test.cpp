// Issue 14 on the demo character and hand-built clips: local-to-model over a range, two-bone
// and aim IK, root motion, float tracks and their events.
#include "motion_helpers.hpp"

#include <sinew/demo/character.hpp>
#include <sinew/animation/animator.hpp>
#include <sinew/animation/blending.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/animation/float_track.hpp>
#include <sinew/animation/foot_placement.hpp>
#include <sinew/animation/root_motion.hpp>
#include <sinew/animation/track_triggering.hpp>

#include <glm/gtc/constants.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <string>

#include "../worst.hpp"

using namespace sinew::animation;
using namespace motion_test;

namespace {

constexpr float not_a_number = std::numeric_limits<float>::quiet_NaN();

const Model& demo() {
    static const Model model = sinew::demo::make_character();
    return model;
}

std::int32_t joint(const char* name) {
    const auto j = demo().skeleton.find(name);
    EXPECT_GE(j, 0) << name;
    return j;
}

template <class F>
void expect_error(F&& f, const std::string& part) {
    try {
        f();
        ADD_FAILURE() << "no sinew::Error (wanted one saying '" << part << "')";
    } catch (const sinew::Error& e) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
}

void expect_near(glm::vec3 a, glm::vec3 b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

// ---- local-to-model over a range

TEST(LocalToModelRange, RecomputesOnlyTheSubtreeOfFrom) {
    Posed p = pose(demo(), 0, 0.3f);
    const auto thigh = joint("l_thigh"), toe = joint("l_toe");
    p.locals[std::size_t(thigh)].rotation = glm::angleAxis(0.4f, glm::vec3(1, 0, 0));
    Posed full = p;
    full.update();
    // Stale garbage everywhere the range must not touch shows up if it is written.
    std::vector<glm::mat4> models = p.models;
    const glm::mat4 garbage(7.0f);
    for (std::size_t j = 0; j < models.size(); ++j)
        if (!is_ancestor(demo().skeleton, thigh, std::int32_t(j)) && !is_ancestor(demo().skeleton, std::int32_t(j), thigh))
            models[j] = garbage;
    ASSERT_TRUE((LocalToModelJob{&demo().skeleton, p.locals, models, glm::mat4(1.0f), thigh}.run()));
    for (std::size_t j = 0; j < models.size(); ++j) {
        if (is_ancestor(demo().skeleton, thigh, std::int32_t(j))) {
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) EXPECT_NEAR(models[j][c][r], full.models[j][c][r], 1e-6f) << j;
        } else if (!is_ancestor(demo().skeleton, std::int32_t(j), thigh)) {
            EXPECT_EQ(models[j], garbage) << "joint " << j << " outside the range was written";
        }
    }
    // `to` stops the range: the toe stays stale.
    models[std::size_t(toe)] = garbage;
    ASSERT_TRUE((LocalToModelJob{&demo().skeleton, p.locals, models, glm::mat4(1.0f), thigh, toe - 1}.run()));
    EXPECT_EQ(models[std::size_t(toe)], garbage);
}

TEST(LocalToModelRange, RefusesAFromOutOfRange) {
    Posed p = pose(demo(), -1, 0.0f);
    EXPECT_FALSE((LocalToModelJob{&demo().skeleton, p.locals, p.models, glm::mat4(1.0f), 22}.validate()));
    EXPECT_FALSE((LocalToModelJob{&demo().skeleton, p.locals, p.models, glm::mat4(1.0f), 5, 4}.validate()));
}

// ---- two-bone IK on the demo's left leg (hip, knee, ankle; the knee bends about +X)

namespace {

struct Leg {
    std::int32_t start = joint("l_thigh"), middle = joint("l_shin"), end = joint("l_foot");
};

float lengths_error(const Posed& before, const Posed& after, std::int32_t a, std::int32_t b) {
    return std::abs(glm::length(before.position(a) - before.position(b)) - glm::length(after.position(a) - after.position(b)));
}

}  // namespace

TEST(TwoBoneIK, ReachableTargetsAreReachedAndBonesKeepTheirLength) {
    const Leg leg;
    std::mt19937 rng(14);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), reach(0.25f, 0.98f);
    for (float t : {0.0f, 0.3f, 0.7f}) {
        const Posed rest = pose(demo(), 0, t);
        const float upper = glm::length(rest.position(leg.middle) - rest.position(leg.start));
        const float lower = glm::length(rest.position(leg.end) - rest.position(leg.middle));
        const float chain = upper + lower;
        for (int i = 0; i < 40; ++i) {
            Posed p = rest;
            glm::vec3 dir(unit(rng), -1.0f, unit(rng) * 0.8f);
            const glm::vec3 target = rest.position(leg.start) + glm::normalize(dir) * (reach(rng) * chain);
            const auto r = solve(p, leg.start, leg.middle, leg.end, target, {0, 0, 1}, {1, 0, 0});
            EXPECT_TRUE(r.reached);
            EXPECT_LE(glm::length(p.position(leg.end) - target), 1e-4f * chain) << "time " << t << " target " << i;
            EXPECT_LE(lengths_error(rest, p, leg.start, leg.middle), 1e-5f);
            EXPECT_LE(lengths_error(rest, p, leg.middle, leg.end), 1e-5f);
            // The knee bends forward (+Z of the hip-ankle line), as the hinge says.
            const glm::vec3 line = glm::normalize(target - p.position(leg.start));
            const glm::vec3 knee = p.position(leg.middle) - p.position(leg.start);
            EXPECT_GT(glm::dot(knee - line * glm::dot(knee, line), glm::vec3(0, 0, 1)), 0.0f);
            // And about its hinge the way a knee bends, not folded backwards and rolled round.
            EXPECT_LT(hinge_side(p, leg.start, leg.middle, leg.end, {1, 0, 0}), 0.0f);
        }
    }
}

TEST(TwoBoneIK, UnreachableTargetStraightensTheChainTowardIt) {
    const Leg leg;
    const Posed rest = pose(demo(), 0, 0.3f);
    const float chain = glm::length(rest.position(leg.middle) - rest.position(leg.start)) +
                        glm::length(rest.position(leg.end) - rest.position(leg.middle));
    for (glm::vec3 target : {glm::vec3(0.5f, -2.0f, 0.8f), glm::vec3(0.0f, -1.5f, 0.0f), glm::vec3(3.0f, 0.0f, 0.0f)}) {
        Posed p = rest;
        const auto r = solve(p, leg.start, leg.middle, leg.end, target, {0, 0, 1}, {1, 0, 0});
        EXPECT_FALSE(r.reached);
        const glm::vec3 s = p.position(leg.start), e = p.position(leg.end);
        EXPECT_NEAR(glm::length(e - s), chain, 1e-5f) << "not straight";
        EXPECT_LT(angle_between(e - s, target - s), 1e-4f) << "not toward the target";
        EXPECT_LE(lengths_error(rest, p, leg.start, leg.middle), 1e-5f);
    }
}

TEST(TwoBoneIK, WeightZeroChangesNothingAndWeightsBetweenTurnPartOfTheWay) {
    const Leg leg;
    const Posed rest = pose(demo(), 0, 0.3f);
    const glm::vec3 target = rest.position(leg.start) + glm::vec3(0.2f, -0.6f, 0.3f);
    Posed zero = rest;
    const auto r0 = solve(zero, leg.start, leg.middle, leg.end, target, {0, 0, 1}, {1, 0, 0}, 0.0f);
    EXPECT_EQ(r0.start_correction, glm::quat(1, 0, 0, 0));
    EXPECT_EQ(r0.middle_correction, glm::quat(1, 0, 0, 0));
    for (std::size_t j = 0; j < rest.models.size(); ++j) EXPECT_EQ(zero.models[j], rest.models[j]) << j;
    Posed full = rest, half = rest;
    const auto r1 = solve(full, leg.start, leg.middle, leg.end, target, {0, 0, 1}, {1, 0, 0}, 1.0f);
    const auto rh = solve(half, leg.start, leg.middle, leg.end, target, {0, 0, 1}, {1, 0, 0}, 0.5f);
    EXPECT_LE(glm::length(full.position(leg.end) - target), 1e-4f);
    EXPECT_NEAR(turn_angle(rh.start_correction), 0.5f * turn_angle(r1.start_correction), 1e-5f);
    EXPECT_NEAR(turn_angle(rh.middle_correction), 0.5f * turn_angle(r1.middle_correction), 1e-5f);
}

TEST(TwoBoneIK, ThePoleDecidesTheBendPlane) {
    const Leg leg;
    const Posed rest = pose(demo(), -1, 0.0f);
    const glm::vec3 target = rest.position(leg.start) + glm::vec3(0.0f, -0.6f, 0.1f);
    for (glm::vec3 pole : {glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), glm::vec3(1, 0, 1), glm::vec3(-1, 0.3f, 0.2f)}) {
        Posed p = rest;
        const auto r = solve(p, leg.start, leg.middle, leg.end, target, pole, {1, 0, 0});
        EXPECT_TRUE(r.reached);
        const glm::vec3 s = p.position(leg.start);
        const glm::vec3 line = glm::normalize(target - s);
        const glm::vec3 knee = p.position(leg.middle) - s;
        const glm::vec3 knee_across = knee - line * glm::dot(knee, line), pole_across = pole - line * glm::dot(pole, line);
        EXPECT_LT(angle_between(knee_across, pole_across), 1e-3f) << pole.x << "," << pole.y << "," << pole.z;
    }
}

TEST(TwoBoneIK, TwistTurnsTheBendPlaneAboutTheTargetLine) {
    const Leg leg;
    const Posed rest = pose(demo(), -1, 0.0f);
    const glm::vec3 target = rest.position(leg.start) + glm::vec3(0.0f, -0.6f, 0.1f);
    Posed a = rest, b = rest;
    solve(a, leg.start, leg.middle, leg.end, target, {0, 0, 1}, {1, 0, 0}, 1.0f, 0.0f);
    solve(b, leg.start, leg.middle, leg.end, target, {0, 0, 1}, {1, 0, 0}, 1.0f, 0.5f);
    const glm::vec3 s = rest.position(leg.start), line = glm::normalize(target - s);
    auto across = [&](const Posed& p) {
        const glm::vec3 k = p.position(leg.middle) - s;
        return k - line * glm::dot(k, line);
    };
    EXPECT_NEAR(angle_between(across(a), across(b)), 0.5f, 1e-4f);
    EXPECT_LE(glm::length(b.position(leg.end) - target), 1e-4f);
}

TEST(TwoBoneIK, SoftenEasesTheLastOfTheReach) {
    const Leg leg;
    const Posed rest = pose(demo(), -1, 0.0f);
    const float chain = 0.86f;
    const glm::vec3 s = rest.position(leg.start);
    float previous = 0.0f;
    for (float f : {0.5f, 0.85f, 0.9f, 0.95f, 1.0f, 1.2f}) {
        Posed p = rest;
        const glm::vec3 target = s + glm::vec3(0, -f * chain, 0.01f);
        const auto r = solve(p, leg.start, leg.middle, leg.end, target, {0, 0, 1}, {1, 0, 0}, 1.0f, 0.0f, 0.8f);
        const float reach = glm::length(p.position(leg.end) - s);
        EXPECT_EQ(r.reached, f <= 0.8f) << f;
        if (f <= 0.8f) {
            EXPECT_NEAR(reach, glm::length(target - s), 1e-4f);
        }
        EXPECT_GT(reach, previous) << "the reach must keep growing";
        EXPECT_LT(reach, chain);
        previous = reach;
    }
}

TEST(TwoBoneIK, JointsNeedNotBeDirectParents) {
    // hip -> twist -> knee -> twist -> ankle, the twist joints turned.
    const Skeleton skeleton({"hip", "upper_twist", "knee", "lower_twist", "ankle"}, {-1, 0, 1, 2, 3},
                            {Transform{{0, 1, 0}, glm::angleAxis(0.3f, glm::vec3(0, 1, 0)), glm::vec3(1)},
                             Transform{{0, -0.2f, 0}, glm::angleAxis(0.7f, glm::vec3(0, 1, 0)), glm::vec3(1)},
                             Transform{{0, -0.25f, 0}, glm::angleAxis(0.2f, glm::vec3(1, 0, 0)), glm::vec3(1)},
                             Transform{{0, -0.2f, 0.02f}, glm::angleAxis(-0.5f, glm::vec3(0, 1, 0)), glm::vec3(1)},
                             Transform{{0, -0.25f, 0}, {1, 0, 0, 0}, glm::vec3(1)}});
    Model model;
    model.skeleton = skeleton;
    Posed p = pose(model, -1, 0.0f);
    const glm::vec3 axis = bend_axis(p, 0, 2, 4);
    const glm::vec3 target(0.3f, 0.3f, 0.4f);
    const Posed before = p;
    const auto r = solve(p, 0, 2, 4, target, {0, 0, 1}, axis);
    EXPECT_TRUE(r.reached);
    EXPECT_LE(glm::length(p.position(4) - target), 1e-4f * 0.9f);
    EXPECT_LE(lengths_error(before, p, 0, 2), 1e-5f);
    EXPECT_LE(lengths_error(before, p, 2, 4), 1e-5f);
}

TEST(TwoBoneIK, DegenerateInputGivesADefinedResult) {
    const Leg leg;
    const Posed rest = pose(demo(), 0, 0.3f);
    const glm::vec3 s = rest.position(leg.start);
    auto check = [&](const Posed& p, const TwoBoneResult& r) {
        EXPECT_TRUE(finite(r.start_correction) && finite(r.middle_correction));
        for (const auto& m : p.models) EXPECT_TRUE(finite(m));
        EXPECT_LE(lengths_error(rest, p, leg.start, leg.middle), 1e-5f);
        EXPECT_LE(lengths_error(rest, p, leg.middle, leg.end), 1e-5f);
    };
    {   // Target on the start joint: folded as far as it goes, direction kept.
        Posed p = rest;
        const auto r = solve(p, leg.start, leg.middle, leg.end, s, {0, 0, 1}, {1, 0, 0});
        check(p, r);
        EXPECT_FALSE(r.reached);
        EXPECT_NEAR(glm::length(p.position(leg.end) - s), 0.44f - 0.42f, 1e-4f);
    }
    {   // Pole along the chain: reached, bend plane from the swing.
        Posed p = rest;
        const glm::vec3 target = s + glm::vec3(0.1f, -0.7f, 0.0f);
        const auto r = solve(p, leg.start, leg.middle, leg.end, target, target - s, {1, 0, 0});
        check(p, r);
        EXPECT_TRUE(r.reached);
    }
    {   // A straight chain with a target straight down it: bends the way the axis says.
        Posed p = pose(demo(), -1, 0.0f);
        const Posed straight = p;
        const auto r = solve(p, leg.start, leg.middle, leg.end, s + glm::vec3(0, -0.6f, 0) + (straight.position(leg.start) - s),
                             {0, 0, 1}, {1, 0, 0});
        EXPECT_TRUE(r.reached);
        EXPECT_GT(p.position(leg.middle).z, straight.position(leg.middle).z + 0.1f) << "knee did not bend forward";
    }
    {   // A zero-length bone: the middle joint is left alone, the start still aims.
        const Skeleton sk({"a", "b", "c"}, {-1, 0, 1}, {Transform{}, Transform{{0, -0.5f, 0}}, Transform{}});
        Model model;
        model.skeleton = sk;
        Posed p = pose(model, -1, 0.0f);
        TwoBoneResult r;
        ASSERT_NO_THROW(r = solve(p, 0, 1, 2, {0.5f, 0, 0}, {0, 0, 1}, {1, 0, 0}));
        EXPECT_EQ(r.middle_correction, glm::quat(1, 0, 0, 0));
        EXPECT_TRUE(finite(r.start_correction));
        EXPECT_TRUE(r.reached);
        expect_near(p.position(2), {0.5f, 0, 0}, 1e-5f);
    }
}

TEST(TwoBoneIK, BadInputIsRefusedWithAReason) {
    const Leg leg;
    const Posed p = pose(demo(), 0, 0.3f);
    glm::quat a(0.5f, 0.5f, 0.5f, 0.5f), b = a;
    TwoBoneIKJob job{&demo().skeleton, p.models, leg.start, leg.middle, leg.end, glm::vec3(0, 0.3f, 0.2f)};
    job.start_correction = &a;
    job.middle_correction = &b;
    ASSERT_TRUE(job.validate()) << job.problem();
    auto refused = [&](TwoBoneIKJob bad, const std::string& why) {
        ASSERT_FALSE(bad.validate());
        EXPECT_NE(std::string(bad.problem()).find(why), std::string::npos) << bad.problem();
        EXPECT_FALSE(bad.run());
        EXPECT_EQ(a, glm::quat(0.5f, 0.5f, 0.5f, 0.5f)) << "output written on refusal";
    };
    TwoBoneIKJob bad = job;
    bad.middle = joint("r_shin");
    refused(bad, "not an ancestor");
    bad = job;
    bad.start = leg.end;
    bad.end = leg.start;
    refused(bad, "not an ancestor");
    bad = job;
    bad.pole = glm::vec3(0.0f);
    refused(bad, "pole");
    bad = job;
    bad.pole = glm::vec3(not_a_number, 0, 1);
    refused(bad, "pole");
    bad = job;
    bad.middle_axis = glm::vec3(0.0f);
    refused(bad, "axis");
    bad = job;
    bad.middle_axis = glm::vec3(std::numeric_limits<float>::infinity(), 0, 0);
    refused(bad, "axis");
    bad = job;
    bad.target = glm::vec3(not_a_number);
    refused(bad, "target");
    bad = job;
    bad.weight = 1.5f;
    refused(bad, "weight");
    bad = job;
    bad.end = 99;
    refused(bad, "out of range");
}

// ---- aim IK on the demo's head (eyes 0.1 forward and up of the head joint, looking +Z)

namespace {

const glm::vec3 eyes(0.0f, 0.08f, 0.1f), forward(0, 0, 1), up(0, 1, 0);

// The angle between the eyes' forward ray and the direction from the eyes to the target.
float aim_error(const Posed& p, std::int32_t j, glm::vec3 target) {
    const glm::mat4& m = p.models[std::size_t(j)];
    const glm::vec3 from = glm::vec3(m * glm::vec4(eyes, 1.0f));
    const glm::vec3 ray = glm::mat3(m) * forward;
    return angle_between(ray, target - from);
}

glm::quat aim(Posed& p, std::int32_t j, glm::vec3 target, float weight, bool* reached = nullptr,
              glm::vec3 pole = {0, 1, 0}, float twist = 0.0f) {
    glm::quat c;
    AimIKJob job{p.models[std::size_t(j)], target, forward, eyes, up, pole, twist, weight, &c, reached};
    EXPECT_TRUE(job.run()) << (job.problem() ? job.problem() : "");
    apply_correction(p.locals[std::size_t(j)], c);
    LocalToModelJob{p.skeleton, p.locals, p.models, glm::mat4(1.0f), j}.run();
    return c;
}

}  // namespace

TEST(AimIK, TheAimReachesReachableTargets) {
    const auto head = joint("head");
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    for (float t : {0.0f, 0.5f}) {
        const Posed rest = pose(demo(), 1, t);
        for (int i = 0; i < 50; ++i) {
            Posed p = rest;
            const glm::vec3 target = rest.position(head) + glm::vec3(unit(rng), unit(rng) * 0.5f, unit(rng)) * 3.0f +
                                     glm::vec3(0, 0, 0.3f);
            bool reached = false;
            aim(p, head, target, 1.0f, &reached);
            EXPECT_TRUE(reached);
            EXPECT_LT(aim_error(p, head, target), 1e-4f) << "target " << i;
            // Up leans towards the pole (+Y) across the aim line.
            const glm::vec3 line = glm::normalize(target - p.position(head));
            const glm::vec3 u = glm::mat3(p.models[std::size_t(head)]) * up;
            const glm::vec3 pole(0, 1, 0);
            EXPECT_LT(angle_between(u - line * glm::dot(u, line), pole - line * glm::dot(pole, line)), 1e-3f);
        }
    }
}

TEST(AimIK, WeightsScaleTheTurn) {
    const auto head = joint("head");
    const Posed rest = pose(demo(), 1, 0.3f);
    const glm::vec3 target = rest.position(head) + glm::vec3(1.5f, 0.4f, 0.8f);
    Posed full = rest;
    const float whole = turn_angle(aim(full, head, target, 1.0f));
    ASSERT_GT(whole, 0.5f);
    for (float w : {0.0f, 0.25f, 0.5f, 0.9f}) {
        Posed p = rest;
        const glm::quat c = aim(p, head, target, w);
        EXPECT_NEAR(turn_angle(c), w * whole, 1e-5f) << w;
        if (w == 0.0f) {
            EXPECT_EQ(c, glm::quat(1, 0, 0, 0));
        }
    }
}

TEST(AimIK, AChainWithWeightsPerJointEndsExact) {
    const std::vector<std::int32_t> chain{joint("spine"), joint("chest"), joint("neck"), joint("head")};
    const std::vector<float> weights{0.3f, 0.3f, 0.5f, 1.0f};
    const Posed rest = pose(demo(), 0, 0.4f);
    for (glm::vec3 target : {glm::vec3(2.0f, 1.2f, 1.0f), glm::vec3(-1.0f, 0.5f, 2.0f), glm::vec3(0.3f, 2.5f, 0.5f)}) {
        Posed p = rest;
        bool reached = false;
        AimChainJob job{&demo().skeleton, chain, weights, target, forward, eyes, up, {0, 1, 0}, 0.0f, p.locals, p.models,
                        &reached};
        ASSERT_TRUE(job.run()) << (job.problem() ? job.problem() : "");
        EXPECT_TRUE(reached);
        EXPECT_LT(aim_error(p, joint("head"), target), 1e-4f);
        // The models are those of the corrected locals, arms included.
        Posed check = p;
        check.update();
        for (std::size_t j = 0; j < p.models.size(); ++j)
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) ASSERT_NEAR(p.models[j][c][r], check.models[j][c][r], 1e-6f);
        // The spine turned 0.3 of what turning it alone would have taken.
        const glm::mat4 head_in_spine = glm::inverse(rest.models[std::size_t(chain[0])]) * rest.models[std::size_t(chain[3])];
        glm::quat alone;
        const glm::quat to_local = model_rotation(head_in_spine);
        AimIKJob single{rest.models[std::size_t(chain[0])], target, to_local * forward,
                        glm::vec3(head_in_spine * glm::vec4(eyes, 1.0f)), to_local * up, {0, 1, 0}, 0.0f, 1.0f, &alone};
        ASSERT_TRUE(single.run());
        const glm::quat spine_turn = glm::inverse(rest.locals[std::size_t(chain[0])].rotation) * p.locals[std::size_t(chain[0])].rotation;
        EXPECT_NEAR(turn_angle(spine_turn), 0.3f * turn_angle(alone), 1e-4f);
    }
}

TEST(AimIK, DegenerateTargetsGiveNoNaN) {
    const auto head = joint("head");
    const Posed rest = pose(demo(), 1, 0.3f);
    const glm::vec3 h = rest.position(head);
    const glm::mat4& m = rest.models[std::size_t(head)];
    for (glm::vec3 target : {h, h + glm::vec3(0, 0.01f, 0.0f), glm::vec3(m * glm::vec4(eyes, 1.0f)), h + glm::vec3(0, 5, 0)}) {
        for (glm::vec3 pole : {glm::vec3(0, 1, 0), target - h + glm::vec3(0, 1e-9f, 0)}) {
            if (!(glm::length(pole) > 0.0f)) continue;
            Posed p = rest;
            bool reached = true;
            const glm::quat c = aim(p, head, target, 1.0f, &reached, pole);
            EXPECT_TRUE(finite(c));
            for (const auto& model : p.models) EXPECT_TRUE(finite(model));
        }
    }
    Posed p = rest;
    bool reached = true;
    EXPECT_EQ(aim(p, head, h, 1.0f, &reached), glm::quat(1, 0, 0, 0)) << "a target on the joint turns nothing";
    EXPECT_FALSE(reached);
    p = rest;
    aim(p, head, h + glm::vec3(0, 0.01f, 0.0f), 1.0f, &reached);
    EXPECT_FALSE(reached) << "inside the eyes' offset, the ray cannot pass through the target";
}

TEST(AimIK, BadInputIsRefusedWithAReason) {
    const Posed p = pose(demo(), 1, 0.3f);
    glm::quat c(1, 0, 0, 0);
    AimIKJob job{p.models[5], glm::vec3(0, 2, 2), forward, eyes, up, {0, 1, 0}, 0.0f, 1.0f, &c};
    ASSERT_TRUE(job.validate());
    AimIKJob bad = job;
    bad.forward = glm::vec3(0);
    EXPECT_NE(std::string(bad.problem()).find("forward"), std::string::npos);
    EXPECT_FALSE(bad.run());
    bad = job;
    bad.pole = glm::vec3(not_a_number);
    EXPECT_NE(std::string(bad.problem()).find("pole"), std::string::npos);
    bad = job;
    bad.up = glm::vec3(0);
    EXPECT_NE(std::string(bad.problem()).find("up"), std::string::npos);
    Posed q = p;
    const std::vector<std::int32_t> not_a_chain{joint("head"), joint("spine")};
    const std::vector<float> weights{1.0f, 1.0f};
    AimChainJob chain{&demo().skeleton, not_a_chain, weights, glm::vec3(0, 2, 2), forward, eyes, up, {0, 1, 0}, 0.0f,
                      q.locals, q.models};
    EXPECT_NE(std::string(chain.problem()).find("not an ancestor"), std::string::npos);
    EXPECT_FALSE(chain.run());
}

// ---- root motion

namespace {

// root -> hips -> leg. The hips travel `stride` along +Z per second and bob, and turn by
// `turn` radians about +Y over the clip, while leaning forward a little.
struct Walker {
    Model model;
    Walker(float stride, float turn, float x_drift = 0.0f) {
        model.skeleton = Skeleton({"root", "hips", "leg"}, {-1, 0, 1},
                                  {Transform{}, Transform{{0.3f, 1.0f, -0.2f}}, Transform{{0, -0.9f, 0}}});
        Clip clip("walk", 1.0f, 3);
        std::vector<float> times;
        std::vector<glm::vec3> translations;
        std::vector<glm::quat> rotations;
        for (int k = 0; k <= 30; ++k) {
            const float t = float(k) / 30.0f;
            times.push_back(t);
            translations.push_back({0.3f + x_drift * t, 1.0f + 0.05f * std::cos(glm::two_pi<float>() * t * 2.0f),
                                    -0.2f + stride * t});
            rotations.push_back(glm::angleAxis(turn * t, glm::vec3(0, 1, 0)) *
                                glm::angleAxis(0.1f + 0.05f * std::sin(glm::two_pi<float>() * t), glm::vec3(1, 0, 0)));
        }
        clip.set_translation(1, times, translations);
        clip.set_rotation(1, times, rotations);
        model.clips.push_back(std::move(clip));
    }
};

glm::mat4 joint_model(const Model& model, const Clip& clip, std::int32_t j, float t) {
    Posed p;
    p.skeleton = &model.skeleton;
    p.locals.assign(model.skeleton.rest().begin(), model.skeleton.rest().end());
    p.models.resize(model.skeleton.size());
    SamplingContext context(clip);
    SamplingJob{&clip, t, Wrap::clamp, &context, model.skeleton.rest(), p.locals}.run();
    p.update();
    return p.models[std::size_t(j)];
}

void expect_matrix_near(const glm::mat4& a, const glm::mat4& b, float tol) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], tol) << "column " << c << " row " << r;
}

}  // namespace

TEST(RootMotion, ExtractionMovesTravelIntoTheTrackAndKeepsTheRest) {
    Walker w(1.2f, 0.6f, 0.25f);
    const Clip original = w.model.clips[0];
    Clip clip = original;
    const MotionTrack track = extract_root_motion(clip, w.model.skeleton, "hips");
    EXPECT_EQ(track.cycle().yaw, track.yaws().back());
    EXPECT_NEAR(track.cycle().yaw, 0.6f, 1e-5f);
    for (int k = 0; k <= 30; ++k) {
        const float t = float(k) / 30.0f;
        const glm::mat4 before = joint_model(w.model, original, 1, t), after = joint_model(w.model, clip, 1, t);
        // Motion times the clip's remaining pose is the original pose.
        expect_matrix_near(to_matrix(track.sample(t)) * after, before, 2e-5f);
        // What stays: the bob (y) and the lean; what goes: the travel in x and z and the turn.
        EXPECT_NEAR(after[3].x, 0.3f, 2e-5f);
        EXPECT_NEAR(after[3].z, -0.2f, 2e-5f);
        EXPECT_NEAR(after[3].y, before[3].y, 1e-6f);
        const glm::quat q = model_rotation(after);
        EXPECT_NEAR(2.0f * std::atan2(q.y, q.w), 0.0f, 1e-4f) << "yaw left in the clip at " << t;
    }
    expect_matrix_near(joint_model(w.model, clip, 1, 0.0f), joint_model(w.model, original, 1, 0.0f), 1e-6f);
}

TEST(RootMotion, EachComponentIsSelectable) {
    Walker w(1.2f, 0.6f, 0.25f);
    Clip clip = w.model.clips[0];
    MotionExtraction only_z;
    only_z.joint = 1;
    only_z.x = false;
    only_z.yaw = false;
    const MotionTrack track = extract_root_motion(clip, w.model.skeleton, only_z);
    EXPECT_NEAR(track.cycle().translation.z, 1.2f, 1e-5f);
    EXPECT_EQ(track.cycle().translation.x, 0.0f);
    EXPECT_EQ(track.cycle().yaw, 0.0f);
    const glm::mat4 end = joint_model(w.model, clip, 1, 1.0f);
    EXPECT_NEAR(end[3].x, 0.3f + 0.25f, 1e-5f) << "x drift stays in the clip";
    EXPECT_NEAR(end[3].z, -0.2f, 1e-5f);
    Clip again = w.model.clips[0];
    MotionExtraction vertical;
    vertical.joint = 1;
    vertical.x = vertical.z = vertical.yaw = false;
    vertical.y = true;
    const MotionTrack bob = extract_root_motion(again, w.model.skeleton, vertical);
    const Clip& original = w.model.clips[0];
    EXPECT_NEAR(bob.sample(0.25f).translation.y,
                joint_model(w.model, original, 1, 0.25f)[3].y - joint_model(w.model, original, 1, 0.0f)[3].y, 1e-6f);
    EXPECT_LT(bob.sample(0.25f).translation.y, -0.09f);
    EXPECT_NEAR(joint_model(w.model, again, 1, 0.25f)[3].y, joint_model(w.model, original, 1, 0.0f)[3].y, 1e-6f);
}

TEST(RootMotion, TenLoopsMoveTenStridesWithNoJumpAtTheWrap) {
    Walker w(1.2f, 0.0f);
    Clip clip = w.model.clips[0];
    const MotionTrack track = extract_root_motion(clip, w.model.skeleton, "hips");
    expect_near(track.at(10.0).translation, {0, 0, 12.0f}, 1e-4f);
    for (int loop = 1; loop <= 10; ++loop) {
        const double wrap = loop;
        // The world-space hips just before and after each wrap: the motion times the clip's pose.
        const glm::mat4 before = to_matrix(track.at(wrap - 1e-4)) * joint_model(w.model, clip, 1, 1.0f - 1e-4f);
        const glm::mat4 after = to_matrix(track.at(wrap + 1e-4)) * joint_model(w.model, clip, 1, 1e-4f);
        EXPECT_LT(glm::length(glm::vec3(after[3] - before[3])), 1e-3f) << "jump at loop " << loop;
    }
}

TEST(RootMotion, TurnsAccumulateAcrossLoops) {
    Walker w(1.0f, glm::half_pi<float>());
    Clip clip = w.model.clips[0];
    const MotionTrack track = extract_root_motion(clip, w.model.skeleton, "hips");
    // Four quarter turns: a closed path, facing the start direction again.
    const Motion four = track.at(4.0);
    EXPECT_NEAR(four.yaw, glm::two_pi<float>(), 1e-4f);
    EXPECT_LT(glm::length(four.translation), 1e-4f);
    const Motion two = track.at(2.0);
    EXPECT_GT(glm::length(two.translation), 1.0f);
    // Backwards in time too: at(-1) undoes one loop.
    const Motion back = compose(track.at(-1.0), track.at(1.0));
    EXPECT_LT(glm::length(back.translation), 1e-5f);
    EXPECT_NEAR(back.yaw, 0.0f, 1e-6f);
}

TEST(RootMotion, DeltasBetweenTwoTimesInBothDirections) {
    Walker w(1.3f, 0.8f);
    Clip clip = w.model.clips[0];
    const MotionTrack track = extract_root_motion(clip, w.model.skeleton, "hips");
    auto delta = [&](double from, double to) {
        Motion m;
        EXPECT_TRUE((RootMotionJob{&track, from, to, Wrap::loop, &m}.run()));
        return m;
    };
    // Forward over the wrap, then back: exact inverses.
    const Motion forward = delta(0.9, 1.1), backward = delta(1.1, 0.9);
    const Motion none = compose(forward, backward);
    EXPECT_LT(glm::length(none.translation), 1e-6f);
    EXPECT_NEAR(none.yaw, 0.0f, 1e-6f);
    // Small steps add up to the whole, across three wraps.
    Motion sum;
    for (int i = 0; i < 37; ++i) sum = compose(sum, delta(0.1 * i, 0.1 * (i + 1)));
    const Motion whole = delta(0.0, 3.7);
    expect_near(sum.translation, whole.translation, 1e-4f);
    EXPECT_NEAR(sum.yaw, whole.yaw, 1e-5f);
    // Over the wrap, the delta is what the clip does in those 0.2 s: no jump.
    EXPECT_NEAR(glm::length(forward.translation), 0.2f * 1.3f, 0.02f);
    // Far into play, only the loops between the two times count: no precision lost.
    const Motion late = delta(100000.25, 100000.45), early = delta(0.25, 0.45);
    expect_near(late.translation, early.translation, 1e-5f);
    EXPECT_NEAR(late.yaw, early.yaw, 1e-6f);
    // Clamped playback stops at the end.
    Motion clamped;
    ASSERT_TRUE((RootMotionJob{&track, 0.5, 3.0, Wrap::clamp, &clamped}.run()));
    const Motion rest_of_clip = delta(0.5, 1.0);
    expect_near(clamped.translation, rest_of_clip.translation, 1e-5f);
}

TEST(RootMotion, BlendsByWeightLikeThePose) {
    const Motion walk{{0, 0, 0.02f}, 0.01f}, run{{0, 0, 0.06f}, -0.03f};
    const Motion motions[] = {walk, run};
    const float fade = crossfade_weight(0.25f, 1.0f);
    const float weights[] = {1.0f - fade, fade};
    Motion out;
    ASSERT_TRUE((MotionBlendJob{motions, weights, &out}.run()));
    EXPECT_NEAR(out.translation.z, 0.02f + fade * 0.04f, 1e-7f);
    EXPECT_NEAR(out.yaw, 0.01f - fade * 0.04f, 1e-7f);
    const float layer_weights[] = {2.0f, 6.0f};  // normalised like BlendingJob
    ASSERT_TRUE((MotionBlendJob{motions, layer_weights, &out}.run()));
    EXPECT_NEAR(out.translation.z, 0.05f, 1e-7f);
    const float none[] = {0.0f, 0.0f};
    ASSERT_TRUE((MotionBlendJob{motions, none, &out}.run()));
    EXPECT_EQ(out.translation, glm::vec3(0.0f));
}

// Two walks of the Walker skeleton, a straight one and a turning one, with their motion taken
// out, and a third clip without motion: what an Animator blends.
struct TwoWalks {
    Model model;
    std::vector<MotionTrack> motions;
    TwoWalks() {
        Walker straight(1.2f, 0.0f), turning(0.6f, 0.8f);
        model = straight.model;
        Clip turn = turning.model.clips[0];
        motions.push_back(extract_root_motion(model.clips[0], model.skeleton, "hips"));
        motions.push_back(extract_root_motion(turn, model.skeleton, "hips"));
        model.clips.push_back(std::move(turn));
        model.clips.push_back(Clip("stand", 1.0f, 3));
    }
    Motion delta(std::size_t clip, double from, double to) const {
        Motion m;
        EXPECT_TRUE((RootMotionJob{&motions[clip], from, to, Wrap::loop, &m}.run()));
        return m;
    }
};

AnimatorInput playing(int clip, float time) {
    AnimatorInput in;
    in.base = {clip, time, Wrap::loop};
    return in;
}

TEST(AnimatorRootMotion, OneClipMovesByItsTrackAndTenLoopsAreTenStrides) {
    const TwoWalks w;
    const Animator animator(w.model, w.motions);
    const Motion m = animator.root_motion(playing(0, 0.2f), playing(0, 0.7f));
    const Motion want = w.delta(0, 0.2, 0.7);
    expect_near(m.translation, want.translation, 1e-6f);
    // Frame by frame over ten loops: ten strides, and no frame moves more than its share.
    Motion sum;
    float largest = 0.0f;
    for (int frame = 0; frame < 600; ++frame) {
        const Motion step = animator.root_motion(playing(0, float(frame) / 60.0f), playing(0, float(frame + 1) / 60.0f));
        largest = sinew::test::worse(largest, glm::length(step.translation));
        sum = compose(sum, step);
    }
    EXPECT_NEAR(sum.translation.z, 10.0f * w.motions[0].cycle().translation.z, 1e-3f);
    EXPECT_LT(largest, 1.5f * 1.2f / 60.0f);
    // A clip that was not playing before has not moved yet; the rest pose stands still.
    EXPECT_EQ(animator.root_motion(playing(1, 0.3f), playing(0, 0.5f)).translation, glm::vec3(0.0f));
    EXPECT_EQ(animator.root_motion(playing(-1, 0.0f), playing(-1, 0.5f)).translation, glm::vec3(0.0f));
    // Played backward, the motion reverses.
    const Motion back = animator.root_motion(playing(0, 0.7f), playing(0, 0.2f));
    expect_near(compose(m, back).translation, glm::vec3(0.0f), 1e-6f);
}

TEST(AnimatorRootMotion, ACrossFadeBlendsLikeThePoseAndItsEndKeepsTheTargetMoving) {
    const TwoWalks w;
    const Animator animator(w.model, w.motions);
    AnimatorInput from, to;
    from.base = {0, 1.40f, Wrap::loop};
    from.target = {1, 0.10f, Wrap::loop};
    from.fade_elapsed = 0.20f;
    from.fade_duration = 0.5f;
    to = from;
    to.base.time = 1.45f;
    to.target.time = 0.15f;
    to.fade_elapsed = 0.25f;
    const float fade = crossfade_weight(0.25f, 0.5f);
    const Motion a = w.delta(0, 1.40, 1.45), b = w.delta(1, 0.10, 0.15);
    const Motion m = animator.root_motion(from, to);
    expect_near(m.translation, (1.0f - fade) * a.translation + fade * b.translation, 1e-6f);
    EXPECT_NEAR(m.yaw, (1.0f - fade) * a.yaw + fade * b.yaw, 1e-6f);
    EXPECT_GT(fade, 0.1f);
    EXPECT_LT(fade, 0.9f);
    // The fade ends: the target becomes the base and goes on from where it was.
    const AnimatorInput after = playing(1, 0.20f);
    const Motion end = animator.root_motion(to, after), want = w.delta(1, 0.15, 0.20);
    expect_near(end.translation, want.translation, 1e-6f);
    EXPECT_NEAR(end.yaw, want.yaw, 1e-6f);
    // Into a clip without motion: it stands still with its weight.
    AnimatorInput stop = to;
    stop.target.clip = 2;
    from.target.clip = 2;
    const Motion slowing = animator.root_motion(from, stop);
    expect_near(slowing.translation, (1.0f - fade) * a.translation, 1e-6f);
}

TEST(AnimatorRootMotion, AMaskedLayerMovesByItsMaskAtTheMotionJoint) {
    const TwoWalks w;
    const Animator animator(w.model, w.motions);
    std::vector<float> mask{0.0f, 0.8f, 0.0f};  // the hips, where both motions are taken from
    AnimatorInput from = playing(0, 0.3f), to = playing(0, 0.35f);
    from.layer = {1, 0.6f, Wrap::loop};
    to.layer = {1, 0.65f, Wrap::loop};
    from.layer_mask = to.layer_mask = mask;
    from.layer_weight = to.layer_weight = 0.5f;
    const float share = 0.8f * 0.5f;
    const Motion a = w.delta(0, 0.30, 0.35), b = w.delta(1, 0.60, 0.65);
    const Motion m = animator.root_motion(from, to);
    expect_near(m.translation, (1.0f - share) * a.translation + share * b.translation, 1e-6f);
    EXPECT_NEAR(m.yaw, (1.0f - share) * a.yaw + share * b.yaw, 1e-6f);
    // Masked out at the hips: the layer moves nothing however much it moves the arms.
    mask = {1.0f, 0.0f, 1.0f};
    expect_near(animator.root_motion(from, to).translation, a.translation, 1e-6f);
    // More tracks than clips is a mistake.
    std::vector<MotionTrack> too_many(w.motions);
    too_many.resize(4);
    expect_error([&] { Animator(w.model, too_many); }, "4 motion tracks for 3 clips");
}

TEST(RootMotion, BadInputNamesTheProblem) {
    Walker w(1.0f, 0.0f);
    Clip clip = w.model.clips[0];
    expect_error([&] { extract_root_motion(clip, w.model.skeleton, "pelvis"); }, "no joint named 'pelvis'");
    MotionExtraction settings;
    settings.joint = 9;
    expect_error([&] { extract_root_motion(clip, w.model.skeleton, settings); }, "joint 9 does not exist");
    settings.joint = 1;
    settings.x = settings.z = settings.yaw = false;
    expect_error([&] { extract_root_motion(clip, w.model.skeleton, settings); }, "nothing to extract");
    expect_error([&] { extract_root_motion(clip, demo().skeleton, "hips"); }, "the clip has 3 joints");
    expect_error([] { MotionTrack("m", 1.0f, {0.0f, 0.5f, 0.4f, 1.0f}, std::vector<glm::vec3>(4), std::vector<float>(4)); },
                 "comes before");
    Motion m;
    EXPECT_FALSE((RootMotionJob{nullptr, 0.0, 1.0, Wrap::loop, &m}.run()));
}

TEST(RootMotion, TheDemoWalkMovesAsFarAsItsFeetGoBackAndADownFootStaysPut) {
    const MotionTrack motion = sinew::demo::make_walk_motion();
    // While in contact (between the footstep events), each ankle slides back along -Z.
    const Clip& walk = demo().clips[0];
    const FloatTrack* left = walk.find_float_track("left_foot_contact");
    ASSERT_NE(left, nullptr);
    float slide = 0.0f;
    for (const char* foot : {"l_foot", "r_foot"}) {
        const FloatTrack* contact = walk.find_float_track(foot[0] == 'l' ? "left_foot_contact" : "right_foot_contact");
        ASSERT_NE(contact, nullptr);
        TrackEdge edges[4];
        std::size_t count = 0;
        ASSERT_TRUE((TrackTriggeringJob{contact, 1.0f, Wrap::loop, 0.0f, 1.5f, 0.5f, edges, &count}.run()));
        ASSERT_GE(count, 2u);
        const TrackEdge* down = edges[0].rising ? &edges[0] : &edges[1];
        const float lift = down->time + 0.5f;
        slide += joint_model(demo(), walk, joint(foot), down->time)[3].z -
                 joint_model(demo(), walk, joint(foot), lift > 1.0f ? lift - 1.0f : lift)[3].z;
        // Carried by the walk's motion, a foot that is down stays where it landed (the ankle
        // within 1 mm), at 240 samples a second.
        glm::vec3 low(1e9f), high(-1e9f);
        for (int i = 0; i <= 120; ++i) {
            const float t = down->time + 0.5f * float(i) / 120.0f;
            const glm::vec3 ankle(joint_model(demo(), walk, joint(foot), t > 1.0f ? t - 1.0f : t)[3]);
            const glm::vec3 world = ankle + motion.at(t).translation;
            low = glm::min(low, world);
            high = glm::max(high, world);
        }
        EXPECT_LT(glm::length(high - low), 1e-3f) << foot << " slides by " << glm::length(high - low) << " m while down";
    }
    EXPECT_NEAR(motion.cycle().translation.z, slide, 1e-3f);
    expect_near(motion.at(3.0).translation, {0, 0, 3.0f * slide}, 3e-3f);
}

// ---- float tracks and events

TEST(FloatTrack, StepAndLinearKeysClampedAtTheEnds) {
    const FloatTrack step("s", {0.2f, 0.5f, 0.5f, 0.8f}, {1.0f, 2.0f, 3.0f, 4.0f}, Interpolation::step);
    EXPECT_EQ(step.sample(0.0f), 1.0f);
    EXPECT_EQ(step.sample(0.49f), 1.0f);
    EXPECT_EQ(step.sample(0.5f), 3.0f) << "of keys at one time the last wins";
    EXPECT_EQ(step.sample(2.0f), 4.0f);
    const FloatTrack linear("l", {0.0f, 1.0f}, {0.0f, 2.0f});
    EXPECT_FLOAT_EQ(linear.sample(0.25f), 0.5f);
    EXPECT_EQ(linear.sample(-1.0f), 0.0f);
    EXPECT_EQ(linear.sample(3.0f), 2.0f);
}

TEST(FloatTrack, BadKeysAreRefusedNamingTrackAndKey) {
    expect_error([] { FloatTrack("steps", {0.0f, 0.5f, 0.3f}, {0, 1, 0}); }, "float track 'steps': key 2 time");
    expect_error([] { FloatTrack("steps", {0.0f, not_a_number}, {0, 1}); }, "key 1 has a non-finite time");
    expect_error([] { FloatTrack("steps", {0.0f, 1.0f}, {0, std::numeric_limits<float>::infinity()}); }, "non-finite value");
    expect_error([] { FloatTrack("steps", {0.0f, 1.0f}, {0}); }, "1 values for 2 keys");
    expect_error([] { FloatTrack("steps", {}, {}); }, "no keys");
    expect_error([] { FloatTrack("steps", {0.0f}, {0}, Interpolation::cubic); }, "cubic");
    Clip clip("walk", 1.0f, 1);
    clip.add_float_track(FloatTrack("a", {0.0f}, {0.0f}));
    expect_error([&] { clip.add_float_track(FloatTrack("a", {0.0f}, {1.0f})); }, "already a float track named 'a'");
    EXPECT_NE(clip.find_float_track("a"), nullptr);
    EXPECT_EQ(clip.find_float_track("b"), nullptr);
}

namespace {

std::vector<TrackEdge> edges_of(const FloatTrack& track, float from, float to, Wrap wrap = Wrap::loop, float duration = 1.0f,
                                float threshold = 0.5f) {
    std::vector<TrackEdge> edges(64);
    std::size_t count = 0;
    bool truncated = true;
    EXPECT_TRUE((TrackTriggeringJob{&track, duration, wrap, from, to, threshold, edges, &count, &truncated}.run()));
    EXPECT_FALSE(truncated);
    edges.resize(count);
    return edges;
}

}  // namespace

TEST(TrackTriggering, LinearKeysCrossAtTheExactTime) {
    const FloatTrack ramp("ramp", {0.0f, 0.5f, 1.0f}, {0.0f, 1.0f, 0.0f});
    const auto e = edges_of(ramp, 0.0f, 0.99f, Wrap::loop, 1.0f, 0.25f);
    ASSERT_EQ(e.size(), 2u);
    EXPECT_FLOAT_EQ(e[0].time, 0.125f);
    EXPECT_TRUE(e[0].rising);
    EXPECT_FLOAT_EQ(e[1].time, 0.875f);
    EXPECT_FALSE(e[1].rising);
    const FloatTrack step("step", {0.0f, 0.3f, 0.7f}, {0.0f, 1.0f, 0.0f}, Interpolation::step);
    const auto s = edges_of(step, 0.0f, 0.99f);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_FLOAT_EQ(s[0].time, 0.3f);
    EXPECT_FLOAT_EQ(s[1].time, 0.7f);
}

TEST(TrackTriggering, LoopsAndBackwardPlay) {
    const FloatTrack step("step", {0.0f, 0.3f, 0.7f}, {0.0f, 1.0f, 0.0f}, Interpolation::step);
    const auto forward = edges_of(step, 0.1f, 3.1f);
    ASSERT_EQ(forward.size(), 6u);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(forward[std::size_t(2 * k)].time, float(k) + 0.3f, 1e-6f);
        EXPECT_TRUE(forward[std::size_t(2 * k)].rising);
        EXPECT_NEAR(forward[std::size_t(2 * k + 1)].time, float(k) + 0.7f, 1e-6f);
        EXPECT_FALSE(forward[std::size_t(2 * k + 1)].rising);
    }
    const auto backward = edges_of(step, 3.1f, 0.1f);
    ASSERT_EQ(backward.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_NEAR(backward[i].time, forward[5 - i].time, 1e-6f);
        EXPECT_EQ(backward[i].rising, !forward[5 - i].rising) << "backward, a rise is a fall";
    }
    // Negative playback times loop too.
    const auto negative = edges_of(step, -1.0f, 0.0f);
    ASSERT_EQ(negative.size(), 2u);
    EXPECT_NEAR(negative[0].time, -0.7f, 1e-6f);
    // Clamped, nothing happens past the end.
    EXPECT_EQ(edges_of(step, 0.1f, 3.1f, Wrap::clamp).size(), 2u);
}

TEST(TrackTriggering, TheWrapItselfIsAnEdge) {
    // High at the end, low at the start: the value falls at every wrap.
    const FloatTrack track("t", {0.0f, 0.6f}, {0.0f, 1.0f}, Interpolation::step);
    const auto e = edges_of(track, 0.0f, 2.5f);
    ASSERT_EQ(e.size(), 4u);
    EXPECT_FLOAT_EQ(e[0].time, 0.6f);
    EXPECT_TRUE(e[0].rising);
    EXPECT_FLOAT_EQ(e[1].time, 1.0f);
    EXPECT_FALSE(e[1].rising);
    EXPECT_FLOAT_EQ(e[3].time, 2.0f);
}

TEST(TrackTriggering, NothingIsReportedTwiceWhateverTheSteps) {
    const FloatTrack track("t", {0.0f, 0.2f, 0.45f, 0.6f, 0.9f}, {0.0f, 1.0f, 0.2f, 0.9f, 0.0f});
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> step(-0.13f, 0.31f);
    float t = 0.0f;
    std::vector<TrackEdge> all;
    for (int i = 0; i < 400; ++i) {
        const float next = t + step(rng);
        const auto e = edges_of(track, t, next);
        for (const auto& edge : e) {
            EXPECT_TRUE(next > t ? (edge.time > t && edge.time <= next) : (edge.time >= next && edge.time < t));
            all.push_back(edge);
        }
        // Within a call, in the order of play.
        for (std::size_t k = 1; k < e.size(); ++k) EXPECT_TRUE(next > t ? e[k].time >= e[k - 1].time : e[k].time <= e[k - 1].time);
        t = next;
    }
    // Edges alternate rising and falling along the play, whichever way it went: an edge reported
    // twice (or missed) would break the alternation.
    for (std::size_t k = 1; k < all.size(); ++k) EXPECT_NE(all[k].rising, all[k - 1].rising) << "edge " << k;
    // And the steps give what one call over the same span gives, counted net.
    int net = 0;
    for (const auto& e : all) net += e.rising ? 1 : -1;
    EXPECT_EQ(net, (track.sample(std::fmod(t, 1.0f) + (t < 0 ? 1.0f : 0.0f)) > 0.5f) - (track.sample(0.0f) > 0.5f));
}

TEST(TrackTriggering, AFullBufferSaysSo) {
    const FloatTrack step("step", {0.0f, 0.3f, 0.7f}, {0.0f, 1.0f, 0.0f}, Interpolation::step);
    TrackEdge edges[3];
    std::size_t count = 0;
    bool truncated = false;
    ASSERT_TRUE((TrackTriggeringJob{&step, 1.0f, Wrap::loop, 0.0f, 1e6f, 0.5f, edges, &count, &truncated}.run()));
    EXPECT_EQ(count, 3u);
    EXPECT_TRUE(truncated);
    EXPECT_FALSE((TrackTriggeringJob{&step, 1.0f, Wrap::loop, 0.0f, not_a_number, 0.5f, edges, &count}.run()));
    EXPECT_FALSE((TrackTriggeringJob{nullptr, 1.0f, Wrap::loop, 0.0f, 1.0f, 0.5f, edges, &count}.run()));
}

TEST(TrackTriggering, TheDemoFootstepsFallOnEachFootsLowestPoint) {
    const Clip& walk = demo().clips[0];
    ASSERT_EQ(walk.float_tracks().size(), 2u);
    for (const char* foot : {"l_foot", "r_foot"}) {
        const FloatTrack* contact = walk.find_float_track(foot[0] == 'l' ? "left_foot_contact" : "right_foot_contact");
        ASSERT_NE(contact, nullptr);
        // When the ankle reaches its lowest height over one loop (a foot that is down is flat:
        // the first millisecond within 0.5 mm of the lowest), after being more than 1 cm above.
        std::vector<float> heights(1000);
        for (int i = 0; i < 1000; ++i) heights[std::size_t(i)] = joint_model(demo(), walk, joint(foot), float(i) / 1000.0f)[3].y;
        const float lowest = *std::min_element(heights.begin(), heights.end());
        float when = -1.0f;
        for (int i = 0; i < 2000 && when < 0.0f; ++i)
            if (heights[std::size_t(i % 1000)] <= lowest + 5e-4f && heights[std::size_t((i + 999) % 1000)] > lowest + 5e-4f &&
                *std::max_element(heights.begin(), heights.end()) > lowest + 0.01f)
                when = float(i % 1000) / 1000.0f;
        const auto e = edges_of(*contact, 0.0f, 1.0f);
        int steps = 0;
        for (const auto& edge : e) {
            if (!edge.rising) continue;
            ++steps;
            EXPECT_LE(std::abs(edge.time - when), 1.0f / 60.0f) << foot << " footstep at " << edge.time << " s, lowest at " << when;
        }
        EXPECT_EQ(steps, 1) << foot;
    }
}

// ---- foot placement on the demo's walk

namespace {

std::vector<LegChain> demo_legs(float left_ground, float right_ground) {
    return {LegChain{joint("l_thigh"), joint("l_shin"), joint("l_foot"), {1, 0, 0}, left_ground},
            LegChain{joint("r_thigh"), joint("r_shin"), joint("r_foot"), {1, 0, 0}, right_ground}};
}

}  // namespace

TEST(FootPlacement, EachFootFollowsItsGroundAndThePelvisLetsBothReach) {
    for (float t : {0.05f, 0.3f, 0.55f, 0.8f}) {
        const Posed walk = pose(demo(), 0, t);
        for (auto [left, right] : {std::pair{0.15f, 0.0f}, std::pair{0.0f, -0.1f}, std::pair{0.2f, 0.2f}, std::pair{0.0f, 0.0f}}) {
            Posed p = walk;
            const auto legs = demo_legs(left, right);
            float offset = 99.0f;
            bool reached = false;
            FootPlacementJob job{&demo().skeleton, joint("hips"), legs, 0.0f, {0, 0, 1}, 1.0f, p.locals, p.models, &offset,
                                 &reached};
            ASSERT_TRUE(job.run()) << job.problem();
            EXPECT_TRUE(reached) << t << " " << left << " " << right;
            EXPECT_FLOAT_EQ(offset, std::min(left, right));
            EXPECT_NEAR(p.position(joint("hips")).y, walk.position(joint("hips")).y + std::min(left, right), 1e-6f);
            // Each ankle where the walk had it, moved by its own ground.
            expect_near(p.position(joint("l_foot")), walk.position(joint("l_foot")) + glm::vec3(0, left, 0), 1e-4f);
            expect_near(p.position(joint("r_foot")), walk.position(joint("r_foot")) + glm::vec3(0, right, 0), 1e-4f);
            // The models are the locals' (the pelvis's whole subtree updated).
            Posed check = p;
            check.update();
            for (std::size_t j = 0; j < p.models.size(); ++j)
                for (int c = 0; c < 4; ++c) EXPECT_NEAR(glm::length(p.models[j][c] - check.models[j][c]), 0.0f, 1e-5f) << j;
        }
    }
}

TEST(FootPlacement, WeightZeroLeavesTheWalkAndBadInputIsRefused) {
    const Posed walk = pose(demo(), 0, 0.3f);
    Posed p = walk;
    const auto legs = demo_legs(0.3f, -0.2f);
    FootPlacementJob job{&demo().skeleton, joint("hips"), legs, 0.0f, {0, 0, 1}, 0.0f, p.locals, p.models};
    ASSERT_TRUE(job.run());
    for (std::size_t j = 0; j < p.models.size(); ++j)
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(glm::length(p.models[j][c] - walk.models[j][c]), 0.0f, 1e-6f) << j;
    FootPlacementJob bad = job;
    bad.pelvis = joint("chest");
    EXPECT_NE(std::string(bad.problem()).find("not an ancestor of a hip"), std::string::npos);
    auto nan_legs = demo_legs(not_a_number, 0.0f);
    bad = job;
    bad.legs = nan_legs;
    EXPECT_NE(std::string(bad.problem()).find("ground height"), std::string::npos);
    EXPECT_FALSE(bad.run());
}
