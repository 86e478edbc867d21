// Issue 14 from outside: `sinew pose --joints / --root-motion / --ik` and `sinew info`'s
// events, checked against the runtime posing the same model in this process, and their bad
// input (one line, exit 2, nothing written).
#include "process.hpp"

#include <sinew/demo/character.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/import/load.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using sinew::test::bin;
using sinew::test::refused;
using sinew::test::run_program;
using sinew::test::search;

const std::string bcn = std::string(SINEW_ASSIMP_MODELS) + "/X/BCN_Epileptic.X";

fs::path out_folder(const std::string& name) {
    const fs::path p = fs::path(SINEW_TEST_OUT) / "motion_command" / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

struct Joint {
    std::string name;
    int parent = -1;
    glm::vec3 position{0.0f};
    glm::mat4 matrix{1.0f};
};

std::vector<Joint> read_joints(const fs::path& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << path;
    const nlohmann::json j = nlohmann::json::parse(in);
    std::vector<Joint> joints;
    for (const auto& e : j.at("joints")) {
        Joint joint;
        joint.name = e.at("name").get<std::string>();
        joint.parent = e.at("parent").get<int>();
        for (int k = 0; k < 3; ++k) joint.position[k] = e.at("position").at(std::size_t(k)).get<float>();
        EXPECT_EQ(e.at("matrix").size(), 16u);
        for (int k = 0; k < 16; ++k) joint.matrix[k / 4][k % 4] = e.at("matrix").at(std::size_t(k)).get<float>();
        joints.push_back(joint);
    }
    return joints;
}

std::vector<Joint> pose_joints(const std::vector<std::string>& args, const std::string& name, std::string* output = nullptr) {
    const fs::path out = out_folder(name) / "joints.json";
    std::vector<std::string> all{"pose"};
    all.insert(all.end(), args.begin(), args.end());
    all.insert(all.end(), {"--joints", out.string()});
    const auto r = run_program(bin("sinew"), all);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    if (output) *output = r.output;
    return r.exit_code == 0 ? read_joints(out) : std::vector<Joint>{};
}

// The same pose through the runtime in this process.
std::vector<glm::mat4> runtime_pose(const sinew::animation::Model& model, int clip, float seconds) {
    using namespace sinew::animation;
    Pose locals(model.skeleton);
    const Clip& c = model.clips[std::size_t(clip)];
    SamplingContext context(c);
    SamplingJob{&c, seconds, Wrap::loop, &context, model.skeleton.rest(), locals}.run();
    std::vector<glm::mat4> models(model.skeleton.size());
    LocalToModelJob{&model.skeleton, locals, models}.run();
    return models;
}

}  // namespace

TEST(PoseJoints, DemoAndAFileInWorldSpaceAsTheRuntimePosesThem) {
    const auto demo = sinew::demo::make_character();
    const auto file = sinew::import::load(bcn);
    struct Case {
        std::vector<std::string> args;
        const sinew::animation::Model* model;
        float time;
    };
    for (const Case& c : {Case{{"--demo", "--clip", "walk", "--time", "0.3"}, &demo, 0.3f},
                          Case{{bcn, "--time", "1.25"}, &file, 1.25f}}) {
        const auto joints = pose_joints(c.args, "world");
        ASSERT_EQ(joints.size(), c.model->skeleton.size());
        const auto models = runtime_pose(*c.model, 0, c.time);
        for (std::size_t j = 0; j < joints.size(); ++j) {
            EXPECT_EQ(joints[j].name, c.model->skeleton.name(j));
            EXPECT_EQ(joints[j].parent, c.model->skeleton.parent(j));
            EXPECT_LT(joints[j].parent, int(j));
            for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(joints[j].position[k], joints[j].matrix[3][k]);
            for (int col = 0; col < 4; ++col)
                for (int row = 0; row < 4; ++row)
                    EXPECT_NEAR(joints[j].matrix[col][row], models[j][col][row], 1e-5f * (1.0f + std::abs(models[j][col][row])));
        }
    }
}

TEST(PoseRootMotion, ThreeSecondsOfTheWalkAreThreeStridesFromZero) {
    const auto at0 = pose_joints({"--demo", "--clip", "walk", "--root-motion", "--time", "0"}, "rm0");
    std::string said;
    const auto at3 = pose_joints({"--demo", "--clip", "walk", "--root-motion", "--time", "3"}, "rm3", &said);
    const auto in_place = pose_joints({"--demo", "--clip", "walk", "--time", "3"}, "rm3_in_place");
    ASSERT_EQ(at0.size(), 22u);
    ASSERT_EQ(at3.size(), 22u);
    const float stride = sinew::demo::make_walk_motion().cycle().translation.z;
    EXPECT_GT(stride, 0.5f);
    for (std::size_t j = 0; j < at0.size(); ++j) {
        const glm::vec3 d = at3[j].position - at0[j].position;
        EXPECT_NEAR(d.x, 0.0f, 1e-4f) << at0[j].name;
        EXPECT_NEAR(d.y, 0.0f, 1e-4f) << at0[j].name;
        EXPECT_NEAR(d.z, 3.0f * stride, 1e-4f) << at0[j].name;
        EXPECT_LT(glm::length(in_place[j].position - at0[j].position), 1e-4f) << "without --root-motion the walk stays put";
    }
    EXPECT_NE(said.find("root motion the demo walk's motion"), std::string::npos) << said;
    // A file: the motion is extracted from the first joint that translates.
    std::string file_said;
    const auto file = pose_joints({bcn, "--root-motion", "--time", "2"}, "rm_file", &file_said);
    EXPECT_EQ(file.size(), 58u);
    EXPECT_TRUE(search(file_said, "root motion extracted from '[^']+': moved")) << file_said;
}

TEST(PoseIK, TheEndJointLandsOnTheTargetAndTheBonesKeepTheirLengths) {
    struct Case {
        std::vector<std::string> args;
        std::string joint, middle, start;
        glm::vec3 offset;  // the target, from where the joint is without IK
        std::vector<std::string> ik_extra = {};
    };
    for (const Case& c : {Case{{"--demo", "--clip", "walk", "--time", "0.2"}, "l_foot", "l_shin", "l_thigh", {0.05f, 0.15f, 0.1f}},
                          Case{{"--demo", "--clip", "idle", "--time", "0.5"}, "r_hand", "r_forearm", "r_upper_arm",
                               {-0.1f, 0.2f, 0.15f}, {"--pole", "0,0,1"}},
                          Case{{bcn, "--time", "1.0"}, "B_Ankle_Left", "B_Knee_Left", "B_Hip_Left", {0, 0, 0}}}) {
        const auto before = pose_joints(c.args, "ik_before");
        ASSERT_FALSE(before.empty());
        auto index = [&](const std::string& name) {
            for (std::size_t j = 0; j < before.size(); ++j)
                if (before[j].name == name) return j;
            ADD_FAILURE() << name;
            return std::size_t(0);
        };
        const std::size_t e = index(c.joint), m = index(c.middle), s = index(c.start);
        const float upper = glm::length(before[m].position - before[s].position);
        const float lower = glm::length(before[e].position - before[m].position);
        // BCN's units are its own: a target a fifth of the leg away, up and forward.
        const glm::vec3 offset = c.offset == glm::vec3(0) ? glm::vec3(0.1f, 0.2f, 0.1f) * (upper + lower) : c.offset;
        const glm::vec3 target = before[e].position + offset;
        std::ostringstream ik;
        ik.precision(9);
        ik << c.joint << "=" << target.x << "," << target.y << "," << target.z;
        std::vector<std::string> args = c.args;
        args.insert(args.end(), {"--ik", ik.str()});
        args.insert(args.end(), c.ik_extra.begin(), c.ik_extra.end());
        std::string said;
        const auto after = pose_joints(args, "ik_after", &said);
        ASSERT_EQ(after.size(), before.size());
        EXPECT_NE(said.find("reached"), std::string::npos) << said;
        EXPECT_LT(glm::length(after[e].position - target), 1e-4f * (upper + lower)) << c.joint << ": " << said;
        EXPECT_NEAR(glm::length(after[m].position - after[s].position), upper, 1e-5f * (upper + lower));
        EXPECT_NEAR(glm::length(after[e].position - after[m].position), lower, 1e-5f * (upper + lower));
        EXPECT_LT(glm::length(after[s].position - before[s].position), 1e-6f * (upper + lower)) << "the start joint moved";
    }
}

TEST(PoseMotionBadInput, OneLineAndNothingWritten) {
    const fs::path out = out_folder("bad");
    const std::string json = (out / "never.json").string();
    struct Case {
        std::vector<std::string> args;
        std::string error;
    };
    for (const Case& c : {
             Case{{"--demo", "--ik", "no_such_joint=0,1,0"}, "^sinew pose: --ik: no joint named 'no_such_joint'"},
             Case{{"--demo", "--ik", "hips=0,1,0"}, "^sinew pose: --ik: joint 'hips' needs a parent and a grandparent"},
             Case{{"--demo", "--ik", "l_foot=0,1"}, "^sinew pose: --ik"},
             Case{{"--demo", "--ik", "l_foot"}, "^sinew pose: --ik: 'l_foot' is not JOINT=x,y,z"},
             Case{{"--demo", "--ik", "l_foot=0,0.5,0", "--pole", "0,0,0"}, "^sinew pose: --ik: the pole vector is zero"},
             Case{{"--demo", "--pole", "0,0,1"}, "^sinew pose: --pole: only with --ik"},
             Case{{"--demo", "--root-motion", "--root-joint", "tail"}, "^sinew pose: --root-joint: no joint named 'tail'"},
             Case{{bcn, "--demo"}, "^sinew pose: give a MODEL file or --demo, not both"},
         }) {
        std::vector<std::string> args{"pose"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        args.insert(args.end(), {"--joints", json, "--obj", (out / "never.obj").string()});
        EXPECT_TRUE(refused(run_program(bin("sinew"), args), c.error));
        EXPECT_TRUE(fs::is_empty(out)) << c.error;
    }
}

TEST(InfoEvents, TheDemoWalkListsItsFootsteps) {
    const auto r = run_program(bin("sinew"), {"info", "--demo"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("float track 'left_foot_contact': 3 step keys, events rising 0.05 s, falling 0.55 s"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("float track 'right_foot_contact': 3 step keys, events falling 0.05 s, rising 0.55 s"),
              std::string::npos)
        << r.output;
    const auto file = run_program(bin("sinew"), {"info", bcn});
    EXPECT_EQ(file.output.find("float track"), std::string::npos) << "a file without float tracks lists none";
}

TEST(RenderMotion, TheDemoWalksOverTheStepHeadlessAndMotionNeedsTheDemo) {
    const fs::path out = out_folder("render");
    const auto r = run_program(bin("sinew"), {"render", "--demo", "--motion", "--clip", "walk", "--frames", "2", "--fps", "2",
                                              "--size", "160x120", "--cascades", "2", "--out", out.string()});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out / "frame_0000.png")) << r.output;
    EXPECT_TRUE(fs::exists(out / "frame_0001.png")) << r.output;
    const fs::path bad = out_folder("render_bad");
    EXPECT_TRUE(refused(run_program(bin("sinew"), {"render", bcn, "--motion", "--out", bad.string()}),
                          "^sinew render: --motion: only with --demo"));
    EXPECT_TRUE(fs::is_empty(bad));
}
