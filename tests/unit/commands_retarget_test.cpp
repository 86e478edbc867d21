// `sinew pose TARGET --retarget SOURCE`: what it writes is the library's retargeted pose, and bad
// input (a map naming joints that do not exist, leaving the root unmapped, two source joints on
// one target joint, a source without clips) is one error line, exit status 2, nothing written.
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/retarget.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/import/load.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <sys/wait.h>

using namespace sinew;

namespace {

const std::string models = SINEW_ASSIMP_MODELS;
const std::string cmu = models + "/BVH/01_01.bvh";
const std::string bcn = models + "/X/BCN_Epileptic.X";

std::string out_dir() {
    const std::string dir = std::string(SINEW_TEST_OUT) + "/retarget";
    std::filesystem::create_directories(dir);
    return dir;
}

struct CommandRun {
    int status = -1;
    std::string output;  // stdout and stderr
};

CommandRun run(const std::string& arguments) {
    EXPECT_TRUE(std::filesystem::exists(SINEW_COMMAND)) << SINEW_COMMAND;
    CommandRun r;
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(
        popen((std::string(SINEW_COMMAND) + " " + arguments + " 2>&1").c_str(), "r"), pclose);
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe.get())) > 0) r.output.append(buffer, n);
    const int status = pclose(pipe.release());
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::string write_map(const std::string& name, const std::string& text) {
    const std::string path = out_dir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

void expect_refused(const std::string& arguments, const std::string& message, const std::string& never) {
    std::filesystem::remove(never);
    const CommandRun r = run(arguments);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_EQ(r.output.find("sinew pose: " + message), 0u) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
    EXPECT_FALSE(std::filesystem::exists(never)) << never;
}

}  // namespace

TEST(RetargetCommand, PoseWritesTheRetargetedJointsAndMesh) {
    const std::string joints = out_dir() + "/bcn_walk_1.5.json", obj = out_dir() + "/bcn_walk_1.5.obj";
    const CommandRun r = run("pose " + bcn + " --retarget " + cmu + " --time 1.5 --joints " + joints + " --obj " + obj);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("root 'Hips' -> 'B_Root_Pelvis_L', hip-height ratio 0.0"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("left_upper_arm  LeftArm -> B_UpperArm_Left"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("target joints left out, following their parent"), std::string::npos) << r.output;

    // The same pose from the library.
    const animation::Model source = import::load(cmu), target = import::load(bcn);
    const animation::Retargeter retargeter(source.skeleton, target.skeleton,
                                           animation::humanoid_map(source.skeleton, target.skeleton));
    const animation::Clip clip = animation::retarget_clip(retargeter, source.clips[0]);
    animation::Pose locals(target.skeleton);
    animation::SamplingContext context(clip);
    animation::SamplingJob{&clip, 1.5f, animation::Wrap::loop, &context, target.skeleton.rest(), locals}.run();
    std::vector<glm::mat4> world(target.skeleton.size());
    animation::LocalToModelJob{&target.skeleton, locals, world}.run();

    std::ifstream in(joints);
    const nlohmann::json doc = nlohmann::json::parse(in);
    ASSERT_EQ(doc["joints"].size(), target.skeleton.size());
    for (std::size_t j = 0; j < target.skeleton.size(); ++j) {
        const auto& joint = doc["joints"][j];
        EXPECT_EQ(joint["name"], target.skeleton.name(j));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(joint["position"][c].get<double>(), world[j][3][c], 1e-5) << j;
    }
    // Standing on the ground: the lowest vertex a few centimetres from y = 0, not a metre off
    // (the file's own clip stands at y = -1).
    std::ifstream mesh(obj);
    float lowest = 1e30f;
    for (std::string line; std::getline(mesh, line);) {
        float x, y, z;
        if (std::sscanf(line.c_str(), "v %f %f %f", &x, &y, &z) == 3) lowest = std::min(lowest, y);
    }
    EXPECT_GT(lowest, -0.05f);
    EXPECT_LT(lowest, 0.08f);
}

TEST(RetargetCommand, AJsonMapDrivesTheDemoCharacter) {
    const std::string map = write_map("boxing_demo.json", R"({"joints": {
        "Hips": "hips", "Ab": "spine", "Chest": "chest", "Neck": "neck", "Head": "head",
        "LeftShoulder": "l_upper_arm", "LeftElbow": "l_forearm", "LeftWrist": "l_hand",
        "RightShoulder": "r_upper_arm", "RightElbow": "r_forearm", "RightWrist": "r_hand",
        "LeftHip": "l_thigh", "LeftKnee": "l_shin", "LeftAnkle": "l_foot",
        "RightHip": "r_thigh", "RightKnee": "r_shin", "RightAnkle": "r_foot"}})");
    const std::string joints = out_dir() + "/demo_boxing.json";
    const CommandRun r = run("pose --demo --retarget " + models + "/BVH/Boxing_Toes.bvh --map " + map + " --time 8 --joints " + joints);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("17 joints paired by " + map), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::exists(joints));
}

TEST(RetargetCommand, BadInputIsOneLineAndWritesNothing) {
    // BCN_Epileptic's own clip onto the demo character: the smallest files to read (a BVH capture
    // takes a second to parse, and every case here reads its source).
    const std::string never = out_dir() + "/never.json";
    const std::string pose = "pose --demo --retarget " + bcn + " --joints " + never;
    expect_refused(pose + " --map " + write_map("unknown.json", R"({"joints": {"B_Root_Pelvis_L": "hips", "Tail": "spine"}})"),
                   "--map " + out_dir() + "/unknown.json: the map names source joint 'Tail', which the source skeleton does not have",
                   never);
    expect_refused(pose + " --map " + write_map("unknown_target.json", R"({"joints": {"B_Root_Pelvis_L": "pelvis"}})"),
                   "--map " + out_dir() +
                       "/unknown_target.json: the map names target joint 'pelvis', which the target skeleton does not have",
                   never);
    expect_refused(pose + " --map " + write_map("no_root.json", R"({"joints": {"B_Hip_Left": "l_thigh", "B_Spine2": "spine"}})"),
                   "--map " + out_dir() +
                       "/no_root.json: the map leaves the root unmapped: source joints 'B_Hip_Left' and 'B_Spine2' have no "
                       "mapped ancestor in common (map 'B_Root_Pelvis_L')",
                   never);
    expect_refused(pose + " --map " + write_map("two_to_one.json", R"({"joints": {"B_Root_Pelvis_L": "hips",
                   "B_UpperArm_Left": "l_upper_arm", "B_ForeArm_Left": "l_upper_arm"}})"),
                   "--map " + out_dir() +
                       "/two_to_one.json: source joints 'B_ForeArm_Left' and 'B_UpperArm_Left' both map to target joint "
                       "'l_upper_arm'",
                   never);
    expect_refused(pose + " --map " + write_map("broken.json", "{\"joints\": "), "--map: joint map " + out_dir() + "/broken.json: not JSON",
                   never);
    expect_refused("pose --demo --retarget " + models + "/OBJ/box.obj --joints " + never,
                   "--retarget " + models + "/OBJ/box.obj: the file has no clips to retarget", never);
    expect_refused("pose --demo --map x.json --joints " + never, "--map: only with --retarget SOURCE", never);
    expect_refused(pose + " --clip Walk", "--retarget " + bcn + ": clip 'Walk' not found; the clips are: 0 'Epileptisch'", never);
    // A source the built-in map finds nothing humanoid in.
    expect_refused("pose --demo --retarget " + models + "/X/anim_test.x --joints " + never,
                   "--retarget " + models + "/X/anim_test.x: the built-in humanoid map found no joints to pair", never);
}

TEST(RetargetCommand, ARefusedRenderLeavesNoFolder) {
    const std::string folder = out_dir() + "/render_refused";
    std::filesystem::remove_all(folder);
    const CommandRun r = run("render --demo --retarget " + models + "/OBJ/box.obj --out " + folder);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("sinew render: --retarget " + models + "/OBJ/box.obj: the file has no clips to retarget"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(folder));
}
