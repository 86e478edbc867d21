// Retargeting on the files of assimp-testmodels: the CMU capture 01_01.bvh onto itself and onto
// BCN_Epileptic.X (limb directions, feet on the ground), the built-in map on the Biovision and
// Biped names, and joint maps as JSON.
#include <sinew/animation/error.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/retarget.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/import/joint_map.hpp>
#include <sinew/import/load.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "../worst.hpp"

using namespace sinew;
using namespace sinew::animation;

namespace {

const std::string models = SINEW_ASSIMP_MODELS;

const Model& cmu_walk() {
    static const Model m = import::load(models + "/BVH/01_01.bvh");
    return m;
}
const Model& bcn() {
    static const Model m = import::load(models + "/X/BCN_Epileptic.X");
    return m;
}

// Samples a clip and poses the skeleton, with contexts kept across calls (play forward).
struct Player {
    const Skeleton& skeleton;
    const Clip& clip;
    SamplingContext context{clip};
    Pose locals{skeleton};
    std::vector<glm::mat4> models = std::vector<glm::mat4>(skeleton.size());
    const std::vector<glm::mat4>& at(float seconds) {
        EXPECT_TRUE((SamplingJob{&clip, seconds, Wrap::clamp, &context, skeleton.rest(), locals}.run()));
        EXPECT_TRUE((LocalToModelJob{&skeleton, locals, models}.run()));
        return models;
    }
};

glm::vec3 at(const std::vector<glm::mat4>& m, std::int32_t j) { return glm::vec3(m[std::size_t(j)][3]); }

// The key times of a clip (every track of a BVH is keyed on every frame).
std::vector<float> key_times(const Clip& clip) {
    for (std::size_t j = 0; j < clip.joint_count(); ++j)
        if (clip.rotation(j).size()) return {clip.rotation(j).times.begin(), clip.rotation(j).times.end()};
    return {0.0f};
}

float mesh_height(const Model& model) {
    float lo = 1e30f, hi = -1e30f;
    for (const PosedMesh& m : pose_model(model, -1, 0.0f))
        for (const glm::vec3& p : m.positions) {
            lo = std::min(lo, p.y);
            hi = std::max(hi, p.y);
        }
    return hi - lo;
}

}  // namespace

TEST(RetargetFiles, TheCmuCaptureOntoItsOwnSkeletonIsItself) {
    const Skeleton& s = cmu_walk().skeleton;
    JointMap identity;
    for (std::size_t j = 0; j < s.size(); ++j) identity.pairs.push_back({s.name(j), s.name(j)});
    const Retargeter r(s, s, identity);
    const Clip& clip = cmu_walk().clips[0];
    const Clip copy = retarget_clip(r, clip);
    Player a{s, clip}, b{s, copy};
    // Its height: the rest pose's (the capture stands about 27 units tall).
    std::vector<glm::mat4> rest(s.size());
    LocalToModelJob{&s, s.rest(), rest}.run();
    float lo = 1e30f, hi = -1e30f;
    for (const glm::mat4& m : rest) {
        lo = std::min(lo, m[3].y);
        hi = std::max(hi, m[3].y);
    }
    const float tolerance = 1e-5f * (hi - lo);
    // Every 4th of the 2752 frames: 0.36 s under AddressSanitizer, four times that for all.
    const std::vector<float> times = key_times(clip);
    ASSERT_GT(times.size(), 2000u);
    for (std::size_t k = 0; k < times.size(); k += 4) {
        const auto& ma = a.at(times[k]);
        const auto& mb = b.at(times[k]);
        for (std::size_t j = 0; j < s.size(); ++j)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(ma[j][3][c], mb[j][3][c], tolerance) << "t=" << times[k] << " " << s.name(j);
    }
}

TEST(RetargetFiles, TheCmuCaptureOntoBcnEpilepticKeepsLimbDirectionsAndFeetOnTheGround) {
    const Skeleton& source = cmu_walk().skeleton;
    const Skeleton& target = bcn().skeleton;
    MapReport report;
    const JointMap map = humanoid_map(source, target, &report);
    EXPECT_EQ(report.matched.size(), humanoid_role_count) << report.text();
    const Retargeter r(source, target, map);
    // The hip-height ratio: BCN is in metres, about 1/17 of the capture's units.
    EXPECT_NEAR(r.root_scale(), 0.06f, 0.003f);
    const Clip clip = retarget_clip(r, cmu_walk().clips[0]);

    const HumanoidJoints hs = find_humanoid(source), ht = find_humanoid(target);
    using R = HumanoidRole;
    // Upper and lower legs and arms, the spine's two pieces, the neck.
    const std::pair<R, R> bones[] = {
        {R::left_upper_leg, R::left_lower_leg},  {R::left_lower_leg, R::left_foot},
        {R::right_upper_leg, R::right_lower_leg}, {R::right_lower_leg, R::right_foot},
        {R::left_upper_arm, R::left_forearm},    {R::left_forearm, R::left_hand},
        {R::right_upper_arm, R::right_forearm},  {R::right_forearm, R::right_hand},
        {R::spine, R::spine_middle},             {R::spine_middle, R::chest},
        {R::neck, R::head},
    };
    const float height = mesh_height(bcn());
    ASSERT_GT(height, 1.5f);
    ASSERT_LT(height, 2.0f);
    const float k = r.root_scale();
    Player a{source, cmu_walk().clips[0]}, b{target, clip};
    double worst_angle = 0.0, worst_foot = 0.0;
    int planted = 0;
    // The whole clip, every frame.
    for (float t : key_times(cmu_walk().clips[0])) {
        const auto& ms = a.at(t);
        const auto& mt = b.at(t);
        for (const auto& [from, to] : bones) {
            const glm::vec3 ds = glm::normalize(at(ms, hs[to]) - at(ms, hs[from]));
            const glm::vec3 dt = glm::normalize(at(mt, ht[to]) - at(mt, ht[from]));
            const double angle = glm::degrees(std::acos(std::clamp(double(glm::dot(ds, dt)), -1.0, 1.0)));
            worst_angle = sinew::test::worse(worst_angle, angle);
            ASSERT_LT(angle, 5.0) << "t=" << t << " " << role_name(from);
        }
        // Each foot's height above the ground (y = 0 in both) follows the source's, scaled.
        for (R foot : {R::left_foot, R::right_foot}) {
            const float source_height = at(ms, hs[foot]).y, target_height = at(mt, ht[foot]).y;
            const double miss = std::abs(target_height - k * source_height);
            worst_foot = std::max(worst_foot, miss);
            ASSERT_LT(miss, 0.02 * height) << "t=" << t << " " << role_name(foot);
            // Planted (the ankle within 2.5 units of the floor in the capture): so is the target's.
            if (source_height < 2.5f) {
                ++planted;
                EXPECT_LT(target_height, k * 2.5f + 0.02f * height);
            }
        }
    }
    EXPECT_GT(planted, 2000);
    std::printf("worst limb angle %.4f deg, worst foot height miss %.4f (%.2f%% of %.3f)\n", worst_angle, worst_foot,
                100.0 * worst_foot / height, height);
}

TEST(RetargetFiles, TheBuiltInMapReadsBiovisionAndCmuNames) {
    const Model boxing = import::load(models + "/BVH/Boxing_Toes.bvh");
    MapReport report;
    const JointMap map = humanoid_map(boxing.skeleton, cmu_walk().skeleton, &report);
    auto target_of = [&](const char* source) {
        for (const JointPair& p : map.pairs)
            if (p.source == source) return p.target;
        return std::string("(none)");
    };
    EXPECT_EQ(target_of("LeftCollar"), "LeftShoulder");
    EXPECT_EQ(target_of("LeftShoulder"), "LeftArm");
    EXPECT_EQ(target_of("RightElbow"), "RightForeArm");
    EXPECT_EQ(target_of("LeftHip"), "LeftUpLeg");
    EXPECT_EQ(target_of("RightAnkle"), "RightFoot");
    EXPECT_EQ(target_of("Ab"), "LowerBack");
    EXPECT_EQ(report.missing_in_source, std::vector<HumanoidRole>{HumanoidRole::spine_middle});
    // The fingers of the CMU skeleton are left out, and follow the hands.
    EXPECT_NE(std::find(report.unmatched_target.begin(), report.unmatched_target.end(), "LThumb"),
              report.unmatched_target.end());
    const Retargeter r(boxing.skeleton, cmu_walk().skeleton, map);
    const Clip clip = retarget_clip(r, boxing.clips[0]);
    EXPECT_FLOAT_EQ(clip.duration(), boxing.clips[0].duration());
}

TEST(RetargetFiles, JointMapsAsJson) {
    const JointMap map = import::parse_joint_map(R"({"joints": {"Hips": "B_Root_Pelvis_L", "LeftUpLeg": "B_Hip_Left",
                                                     "LeftLeg": "B_Knee_Left", "LeftFoot": "B_Ankle_Left"}})");
    ASSERT_EQ(map.pairs.size(), 4u);
    EXPECT_EQ(map.pairs[1].source, "LeftFoot");  // nlohmann keeps keys sorted
    // A map of the left leg alone: the rest of BCN keeps its rest pose relative to its parent.
    const Retargeter r(cmu_walk().skeleton, bcn().skeleton, map);
    EXPECT_EQ(r.mapped_count(), 4u);
    EXPECT_EQ(r.kind(std::size_t(bcn().skeleton.find("B_Hip_Right"))), Retargeter::Kind::unmapped);
    // Round trip of the built-in map through its JSON form.
    const JointMap built_in = humanoid_map(cmu_walk().skeleton, bcn().skeleton);
    const JointMap again = import::parse_joint_map(import::joint_map_json(built_in));
    ASSERT_EQ(again.pairs.size(), built_in.pairs.size());
    for (const JointPair& p : built_in.pairs)
        EXPECT_NE(std::find_if(again.pairs.begin(), again.pairs.end(),
                               [&](const JointPair& q) { return q.source == p.source && q.target == p.target; }),
                  again.pairs.end());

    auto refused = [](const std::string& text, const std::string& expected) {
        try {
            import::parse_joint_map(text, "joint map test.json");
            ADD_FAILURE() << "accepted: " << text;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("joint map test.json: " + expected), std::string::npos) << e.what();
        }
    };
    refused("{\"joints\": {", "not JSON");
    refused("[1, 2]", "the top level is not an object");
    refused("{}", "no \"joints\" object");
    refused("{\"joints\": [\"Hips\"]}", "\"joints\" is not an object");
    refused("{\"joints\": {\"Hips\": 3}}", "the target of 'Hips' is not a string");
    refused("{\"joints\": {\"Hips\": \"A\", \"Hips\": \"B\"}}", "source joint 'Hips' is mapped twice");
    refused("{\"joint\": {}}", "unknown key 'joint'");
    EXPECT_THROW(import::read_joint_map("/nonexistent/map.json"), Error);
}
