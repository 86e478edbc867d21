// Paths nothing else runs, on real files of assimp-testmodels: what `sinew pose`, `sinew info`
// and `sinew contact-sheet` write, and cross-fades, masks and additive layers on a file's own
// clips against blends worked out here from the two sampled poses.
#include <sinew/animation/animator.hpp>
#include <sinew/animation/blending.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/import/load.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace sinew;

namespace {

const std::string models = SINEW_ASSIMP_MODELS;

std::string out_dir() {
    std::filesystem::create_directories(std::string(SINEW_TEST_OUT) + "/commands");
    return std::string(SINEW_TEST_OUT) + "/commands";
}

// Runs the sinew command (its path comes from CMake: it is part of this build), stdout only.
std::string run(const std::string& arguments, int& status) {
    EXPECT_TRUE(std::filesystem::exists(SINEW_COMMAND)) << SINEW_COMMAND;
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((std::string(SINEW_COMMAND) + " " + arguments).c_str(), "r"), pclose);
    std::string out;
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe.get())) > 0) out.append(buffer, n);
    status = pclose(pipe.release());
    return out;
}

struct Obj {
    std::vector<std::string> objects;
    std::vector<std::size_t> first_vertex;  // per object, 0-based
    std::vector<glm::vec3> vertices;
    std::vector<std::array<std::size_t, 3>> faces;  // 1-based as written
};

Obj read_obj(const std::string& path) {
    Obj obj;
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << path;
    for (std::string line; std::getline(in, line);) {
        std::istringstream s(line);
        std::string kind;
        s >> kind;
        if (kind == "o") {
            std::string name;
            s >> name;
            obj.objects.push_back(name);
            obj.first_vertex.push_back(obj.vertices.size());
        } else if (kind == "v") {
            glm::vec3 v;
            s >> v.x >> v.y >> v.z;
            obj.vertices.push_back(v);
        } else if (kind == "f") {
            std::array<std::size_t, 3> f{};
            s >> f[0] >> f[1] >> f[2];
            obj.faces.push_back(f);
        }
    }
    return obj;
}

void check_pose_command(const std::string& file, int clip, float seconds, const char* skinning,
                        animation::SkinningMethod method, int influences = 4) {
    const std::string path = models + "/" + file;
    SCOPED_TRACE(path + " " + skinning + " " + std::to_string(influences));
    // A path of its own per case: CTest runs the cases of this file in parallel.
    const std::string obj_path = out_dir() + "/pose_" + std::filesystem::path(file).stem().string() + "_" + skinning +
                                 "_" + std::to_string(influences) + ".obj";
    std::filesystem::remove(obj_path);
    int status = 0;
    char args[96];
    std::snprintf(args, sizeof args, " --clip %d --time %.9g --skinning %s --influences %d", clip, double(seconds),
                  skinning, influences);
    const std::string out = run("pose '" + path + "' --obj '" + obj_path + "'" + args, status);
    ASSERT_EQ(status, 0) << out;

    import::Options options;
    options.max_influences = influences;
    const animation::Model model = import::load(path, options);
    const auto posed = animation::pose_model(model, clip, seconds, method);
    const Obj obj = read_obj(obj_path);
    ASSERT_EQ(obj.objects.size(), model.meshes.size());
    std::size_t vertices = 0, faces = 0;
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        EXPECT_EQ(obj.objects[m], std::to_string(m) + "_" + model.meshes[m].name);
        EXPECT_EQ(obj.first_vertex[m], vertices);
        for (std::size_t v = 0; v < posed[m].positions.size(); ++v) {
            // %.9g round-trips a float exactly.
            ASSERT_EQ(obj.vertices.at(vertices + v), posed[m].positions[v]) << "mesh " << m << " vertex " << v;
        }
        const auto& indices = model.meshes[m].indices;
        for (std::size_t i = 0; i < indices.size(); i += 3) {
            const auto& f = obj.faces.at(faces + i / 3);
            for (int k = 0; k < 3; ++k) ASSERT_EQ(f[k], vertices + indices[i + k] + 1);
        }
        vertices += posed[m].positions.size();
        faces += indices.size() / 3;
    }
    EXPECT_EQ(obj.vertices.size(), vertices);
    EXPECT_EQ(obj.faces.size(), faces);
    EXPECT_NE(out.find("wrote " + obj_path + ": " + std::to_string(model.meshes.size()) + " meshes, " +
                       std::to_string(vertices) + " vertices"),
              std::string::npos)
        << out;
}

}  // namespace

TEST(PoseCommand, ObjIsPoseModelLinearAndDualQuaternion) {
    // Testwuson.X: three clips, a mesh with 4 influences per vertex; clip 1 between its keys.
    check_pose_command("X/Testwuson.X", 1, 0.37f, "linear", animation::SkinningMethod::linear);
    check_pose_command("X/Testwuson.X", 1, 0.37f, "dq", animation::SkinningMethod::dual_quaternion);
    // The two differ where joints blend, so the test above tells them apart.
    const animation::Model model = import::load(models + "/X/Testwuson.X");
    const auto a = animation::pose_model(model, 1, 0.37f, animation::SkinningMethod::linear);
    const auto b = animation::pose_model(model, 1, 0.37f, animation::SkinningMethod::dual_quaternion);
    float most = 0.0f;
    for (std::size_t m = 0; m < a.size(); ++m)
        for (std::size_t v = 0; v < a[m].positions.size(); ++v) most = std::max(most, glm::length(a[m].positions[v] - b[m].positions[v]));
    EXPECT_GT(most, 1e-4f);
}

TEST(PoseCommand, EightInfluencesSkinEveryWeightTheFileGives) {
    // animation_with_skeleton.fbx weights vertices to up to 6 bones (ImportInfluences checks
    // the import against Assimp's scene).
    check_pose_command("FBX/animation_with_skeleton.fbx", 0, 0.5f, "linear", animation::SkinningMethod::linear, 8);
    check_pose_command("FBX/animation_with_skeleton.fbx", 0, 0.5f, "dq", animation::SkinningMethod::dual_quaternion, 8);
}

TEST(InfoCommand, JointTreeClipsAndMeshesOfAKnownFile) {
    // simple_skin.gltf, read by hand: three nodes in a chain, one clip of 5.5 s turning the
    // middle node (12 rotation keys), one mesh of 10 vertices and 8 triangles on two joints.
    // The runtime clip's line: its bytes, the float clip's bytes over them, and its error
    // against the tolerance (5.6e-5 of the bind-pose height, which is 1 here).
    const std::string path = models + "/glTF2/simple_skin/simple_skin.gltf";
    int status = 0;
    const std::string out = run("info '" + path + "'", status);
    ASSERT_EQ(status, 0);
    EXPECT_EQ(out, "model " + path +
                       "\n"
                       "joints 3\n"
                       "     0 nodes[0]\n"
                       "     1   nodes[1]\n"
                       "     2     nodes[2]\n"
                       "clips 1\n"
                       "  0 'clip 0' 5.5 s, 1 joints animated, keys T 0 R 12 S 0, 384 bytes\n"
                       // 9 track headers of 24 bytes, 12 times, 12 rotation keys of 3 x 9 bits
                       // and their range: a clip this small is mostly headers.
                       "    runtime clip: 365 bytes (1.05 : 1), max error 4.7e-05 (tolerance 5.6e-05)\n"
                       "meshes 1\n"
                       "  0 'meshes[0]' node 'nodes[0]': 10 vertices, 8 triangles, 2 joints used, max 2 influences, "
                       "material 0\n"
                       "materials 1\n"
                       "  0 '' base color (1, 1, 1, 1), no texture\n"
                       "embedded textures 0\n");
}

TEST(InfoCommand, ListsEveryClipByName) {
    const std::string path = models + "/X/Testwuson.X";
    const animation::Model model = import::load(path);
    ASSERT_EQ(model.clips.size(), 3u);
    int status = 0;
    const std::string out = run("info '" + path + "'", status);
    ASSERT_EQ(status, 0);
    EXPECT_NE(out.find("\nclips 3\n"), std::string::npos) << out;
    EXPECT_NE(out.find("\njoints " + std::to_string(model.skeleton.size()) + "\n"), std::string::npos);
    for (std::size_t c = 0; c < model.clips.size(); ++c)
        EXPECT_NE(out.find("  " + std::to_string(c) + " '" + model.clips[c].name() + "' "), std::string::npos)
            << model.clips[c].name();
    // Each clip's runtime clip, within its tolerance; the two moving clips at less than 2/3 of
    // the float clip's bytes (Wuson_Bind, one key a track, is mostly track headers: 24 bytes
    // each against the float clip's 16).
    std::size_t lines = 0;
    std::vector<float> ratios;
    for (std::size_t at = out.find("    runtime clip: "); at != std::string::npos; at = out.find("    runtime clip: ", at + 1)) {
        ++lines;
        float bytes = 0, ratio = 0, error = 0, tolerance = 0;
        ASSERT_EQ(std::sscanf(out.c_str() + at, "    runtime clip: %f bytes (%f : 1), max error %f (tolerance %f)", &bytes,
                              &ratio, &error, &tolerance), 4) << out.substr(at, 80);
        ratios.push_back(ratio);
        EXPECT_LE(error, tolerance);
    }
    ASSERT_EQ(lines, model.clips.size());
    EXPECT_GT(ratios[0], 1.5f);
    EXPECT_GT(ratios[1], 1.5f);
}

TEST(ContactSheetCommand, SizeAndCellPlacement) {
    // Five 40x20 images of five colours, 2 columns of 64-pixel cells: cells 64x32 with a 4-pixel
    // gap, 3 rows; image k at column k % 2, row k / 2, filling its cell's width.
    const glm::ivec3 colours[] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}, {0, 255, 255}};
    std::string list;
    for (int k = 0; k < 5; ++k) {
        engine::Image image(40, 20);
        for (int y = 0; y < 20; ++y)
            for (int x = 0; x < 40; ++x) {
                auto* p = image.pixel(x, y);
                p[0] = std::uint8_t(colours[k].r), p[1] = std::uint8_t(colours[k].g), p[2] = std::uint8_t(colours[k].b), p[3] = 255;
            }
        const std::string file = out_dir() + "/cell" + std::to_string(k) + ".png";
        engine::save_image(image, file);
        list += " '" + file + "'";
    }
    const std::string sheet_path = out_dir() + "/sheet.png";
    int status = 0;
    run("contact-sheet '" + sheet_path + "'" + list + " --columns 2 --cell 64", status);
    ASSERT_EQ(status, 0);
    const engine::Image sheet = engine::load_image(sheet_path);
    EXPECT_EQ(sheet.width, 4 + 2 * (64 + 4));
    EXPECT_EQ(sheet.height, 4 + 3 * (32 + 4));
    for (int k = 0; k < 5; ++k) {
        const int x = 4 + (k % 2) * 68 + 32, y = 4 + (k / 2) * 36 + 16;
        const auto* p = sheet.pixel(x, y);
        EXPECT_EQ(int(p[0]), colours[k].r) << "cell " << k;
        EXPECT_EQ(int(p[1]), colours[k].g) << "cell " << k;
        EXPECT_EQ(int(p[2]), colours[k].b) << "cell " << k;
    }
    // The sixth cell is empty, and the gaps are the background.
    EXPECT_EQ(int(sheet.pixel(4 + 68 + 32, 4 + 2 * 36 + 16)[0]), 32);
    EXPECT_EQ(int(sheet.pixel(2, 2)[0]), 32);
    EXPECT_EQ(int(sheet.pixel(4 + 64 + 2, 20)[1]), 32);
}

// ---- Blending on a real file's clips ----

namespace {

animation::Pose sampled(const animation::Model& model, int clip, float t) {
    animation::SamplingContext context(model.clips[std::size_t(clip)]);
    animation::Pose pose(model.skeleton.size());
    animation::SamplingJob job{&model.clips[std::size_t(clip)], t, animation::Wrap::loop, &context, model.skeleton.rest(),
                               pose.joints};
    EXPECT_TRUE(job.run());
    return pose;
}

void expect_same(const animation::Transform& a, const animation::Transform& b, const std::string& what) {
    EXPECT_LT(glm::length(a.translation - b.translation), 1e-4f * (1.0f + glm::length(b.translation))) << what;
    EXPECT_GT(std::abs(glm::dot(a.rotation, b.rotation)), 1.0f - 1e-6f) << what;
    EXPECT_LT(glm::length(a.scale - b.scale), 1e-5f) << what;
}

}  // namespace

TEST(BlendingOnFiles, CrossFadeMidpointIsTheHalfwayBlendOfTheTwoSampledPoses) {
    const animation::Model model = import::load(models + "/X/Testwuson.X");
    ASSERT_GE(model.clips.size(), 2u);
    const animation::Pose a = sampled(model, 0, 0.3f), b = sampled(model, 1, 0.45f);
    // Halfway (smoothstep(0.5) = 0.5), and a quarter in (smoothstep(0.25) = 0.15625), which
    // tells "from" and "to" apart.
    for (auto [elapsed, w] : {std::pair{0.25f, 0.5f}, std::pair{0.125f, 0.15625f}}) {
        animation::Animator animator(model);
        animation::AnimatorInput input;
        input.base = {0, 0.3f};
        input.target = {1, 0.45f};
        input.fade_duration = 0.5f;
        input.fade_elapsed = elapsed;
        animator.update(input);
        std::size_t differing = 0;
        for (std::size_t j = 0; j < model.skeleton.size(); ++j) {
            const animation::Transform &x = a.joints[j], &y = b.joints[j];
            animation::Transform blend;
            blend.translation = (1 - w) * x.translation + w * y.translation;
            blend.scale = (1 - w) * x.scale + w * y.scale;
            const glm::quat q = glm::dot(x.rotation, y.rotation) < 0 ? -y.rotation : y.rotation;
            blend.rotation = glm::normalize(glm::quat((1 - w) * x.rotation.w + w * q.w, (1 - w) * x.rotation.x + w * q.x,
                                                      (1 - w) * x.rotation.y + w * q.y, (1 - w) * x.rotation.z + w * q.z));
            expect_same(animator.locals()[j], blend, "joint " + std::to_string(j) + " at weight " + std::to_string(w));
            if (std::abs(glm::dot(x.rotation, y.rotation)) < 0.9999f) ++differing;
        }
        EXPECT_GT(differing, 5u);  // the two clips' poses really differ, so the blend means something
    }
}

TEST(BlendingOnFiles, AMaskedLayerTakesItsJointsAndLeavesTheRest) {
    const animation::Model model = import::load(models + "/X/Testwuson.X");
    const animation::Pose base = sampled(model, 0, 0.2f), layer = sampled(model, 2, 0.6f);
    // The layer on the second half of the joints only.
    std::vector<float> mask(model.skeleton.size(), 0.0f);
    for (std::size_t j = mask.size() / 2; j < mask.size(); ++j) mask[j] = 1.0f;
    animation::Animator animator(model);
    animation::AnimatorInput input;
    input.base = {0, 0.2f};
    input.layer = {2, 0.6f};
    input.layer_mask = mask;
    animator.update(input);
    for (std::size_t j = 0; j < mask.size(); ++j)
        expect_same(animator.locals()[j], mask[j] > 0 ? layer.joints[j] : base.joints[j], "joint " + std::to_string(j));
}

TEST(BlendingOnFiles, AnAdditiveLayerAddsItsDifferenceFromTheReference) {
    const animation::Model model = import::load(models + "/X/Testwuson.X");
    const animation::Pose base = sampled(model, 0, 0.2f), pose = sampled(model, 2, 0.6f), reference = sampled(model, 2, 0.0f);
    animation::Pose out(model.skeleton.size());
    const animation::BlendLayer layers[] = {{base.joints, 1.0f, {}}};
    const animation::AdditiveLayer additive[] = {{pose.joints, reference.joints, 1.0f, {}}};
    animation::BlendingJob job;
    job.layers = layers;
    job.additive = additive;
    job.rest = model.skeleton.rest();
    job.output = out.joints;
    ASSERT_TRUE(job.run());
    for (std::size_t j = 0; j < model.skeleton.size(); ++j) {
        // DESIGN: T += T_pose - T_ref, R = R * (inverse(R_ref) * R_pose), S *= S_pose / S_ref.
        animation::Transform want;
        want.translation = base.joints[j].translation + pose.joints[j].translation - reference.joints[j].translation;
        want.rotation = glm::normalize(base.joints[j].rotation * (glm::inverse(reference.joints[j].rotation) * pose.joints[j].rotation));
        want.scale = base.joints[j].scale * (pose.joints[j].scale / reference.joints[j].scale);
        expect_same(out.joints[j], want, "joint " + std::to_string(j));
    }
}
