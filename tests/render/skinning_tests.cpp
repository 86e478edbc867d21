// The GPU skins exactly where the CPU reference does: positions and normals captured from the
// vertex stage by transform feedback against SkinningJob, on both APIs, for the demo character
// and real files, at several times. Tolerance 1e-4 of the bounding-box diagonal for positions
// (float rounding of a 4-term blend, far below a pixel), 1e-4 for the unit normals.
#include <sinew/animation/animator.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/skinning.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/import/load.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/renderer/frame_renderer.hpp>
#include <sinew/tooling/image_compare.hpp>
#include <sinew/tooling/skinning_capture.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

namespace {

using namespace sinew;

struct Case {
    std::string model;  // path under the assimp models, or "demo"
    engine::Api api;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.model << " on " << engine::api_name(c.api); }

animation::Model load(const std::string& name, std::size_t palette_limit = 1024) {
    if (name == "demo") return demo::make_character();
    import::Options options;
    options.max_palette_joints = palette_limit;
    return import::load(std::string(SINEW_ASSIMP_MODELS) + "/" + name, options);
}

// CPU reference for one mesh: its palette as mat4 and the linear skinning job, positions and
// normals (the exact cofactor transform, unit length).
struct CpuSkinned {
    std::vector<glm::vec3> positions, normals;
};
CpuSkinned cpu_skin(const animation::SkinnedMesh& mesh, std::span<const glm::mat4> joint_models) {
    std::vector<glm::mat4> palette(mesh.joints.size());
    animation::PaletteJob palette_job;
    palette_job.models = joint_models;
    palette_job.joints = mesh.joints;
    palette_job.inverse_bind = mesh.inverse_bind;
    palette_job.palette = palette;
    EXPECT_TRUE(palette_job.run());
    CpuSkinned out{std::vector<glm::vec3>(mesh.vertex_count()), std::vector<glm::vec3>(mesh.vertex_count())};
    animation::SkinningJob job;
    job.palette = palette;
    job.joint_slots = mesh.joint_slots;
    job.weights = mesh.weights;
    job.positions = mesh.positions;
    job.normals = mesh.normals;
    job.out_positions = out.positions;
    job.out_normals = out.normals;
    EXPECT_TRUE(job.run());
    return out;
}

class GpuSkinning : public ::testing::TestWithParam<Case> {};

TEST_P(GpuSkinning, TransformFeedbackPositionsAndNormalsMatchCpuSkinning) {
    const auto& [name, api] = GetParam();
    engine::ContextDesc desc;
    desc.api = api;
    auto context = platform::create_headless_context(desc);
    const engine::ShaderLibrary shaders;
    const animation::Model model = load(name);
    engine::SkinnedModel gpu(*context, model);
    const tooling::SkinningCapture capture(shaders, api, gpu);
    auto palettes = engine::make_palettes(model);
    animation::Animator animator(model);
    // Surfaceless EGL has no default framebuffer; draws need a complete one even when nothing
    // is rasterized.
    engine::RenderTarget target(4, 4);
    target.bind();

    const float duration = model.clips.empty() ? 0.0f : model.clips[0].duration();
    for (float fraction : {0.0f, 0.27f, 0.5f, 0.83f}) {
        animation::AnimatorInput input;
        input.base = {model.clips.empty() ? -1 : 0, fraction * duration, animation::Wrap::loop};
        animator.update(input);
        engine::compute_palettes(model, animator.models(), palettes);
        for (std::size_t m = 0; m < model.meshes.size(); ++m) {
            const CpuSkinned cpu = cpu_skin(model.meshes[m], animator.models());
            const auto gpu_skinned = capture.skin(palettes, m);
            ASSERT_EQ(gpu_skinned.positions.size(), cpu.positions.size());
            ASSERT_EQ(gpu_skinned.normals.size(), cpu.normals.size());
            glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
            for (const auto& p : cpu.positions) {
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
            }
            const float tolerance = 1e-4f * std::max(glm::length(hi - lo), 1e-6f);
            float worst = 0.0f, worst_normal = 0.0f;
            std::size_t compared_normals = 0;
            for (std::size_t v = 0; v < cpu.positions.size(); ++v) {
                worst = std::max(worst, glm::length(gpu_skinned.positions[v] - cpu.positions[v]));
                // Both sides are unit normals of the same cofactor transform; a vertex whose
                // blended matrix is singular has none (the CPU leaves it zero).
                if (glm::length(cpu.normals[v]) < 0.5f) continue;
                ++compared_normals;
                worst_normal = std::max(worst_normal, glm::length(gpu_skinned.normals[v] - cpu.normals[v]));
            }
            EXPECT_LE(worst, tolerance) << "mesh " << m << " '" << model.meshes[m].name << "' at " << fraction * duration
                                        << " s: worst vertex off by " << worst;
            EXPECT_GT(compared_normals, cpu.normals.size() * 9 / 10) << "mesh " << m;
            // 1e-4 of unit length: about 0.006 degrees.
            EXPECT_LE(worst_normal, 1e-4f) << "mesh " << m << " '" << model.meshes[m].name << "' at "
                                           << fraction * duration << " s: worst normal off by " << worst_normal;
        }
    }
    EXPECT_EQ(context->error_count(), 0);
}

std::vector<Case> cases() {
    std::vector<Case> out;
    for (const char* model : {"demo", "glTF2/simple_skin/simple_skin.gltf", "FBX/huesitos.fbx", "X/anim_test.x",
                              "X/BCN_Epileptic.X", "FBX/animation_with_skeleton.fbx"})
        for (auto api : {engine::Api::gl33, engine::Api::gles30}) out.push_back({model, api});
    return out;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
    std::string name = info.param.model + "_" + std::string(engine::api_name(info.param.api));
    for (auto& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

INSTANTIATE_TEST_SUITE_P(Models, GpuSkinning, ::testing::ValuesIn(cases()), case_name);

}  // namespace

namespace {

// A mesh with more joints than one draw may hold is split at import (a palette per part,
// per-draw joint remap) and renders as the whole mesh does: Testwuson.X with a 16-joint limit
// against the same file in one piece.
TEST(PaletteSplit, SplitMeshRendersLikeTheUnsplitOne) {
    for (auto api : {engine::Api::gl33, engine::Api::gles30}) {
        engine::ContextDesc desc;
        desc.api = api;
        auto context = platform::create_headless_context(desc);
        const engine::ShaderLibrary shaders;
        const animation::Model whole = load("X/Testwuson.X", 1024);
        const animation::Model split = load("X/Testwuson.X", 16);
        ASSERT_GT(split.meshes.size(), whole.meshes.size());
        ASSERT_GT(whole.max_palette_size(), 16u);
        ASSERT_LE(split.max_palette_size(), 16u);

        glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (const auto& mesh : animation::pose_model(whole, 0, 0.3f))
            for (const auto& p : mesh.positions) {
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
            }
        engine::Camera camera;
        camera.target = 0.5f * (lo + hi);
        const float radius = 0.5f * glm::length(hi - lo);
        camera.position = camera.target + glm::vec3(0.3f, 0.2f, 1.0f) * radius * 2.5f;
        camera.near_plane = radius * 0.1f;
        camera.far_plane = radius * 10.0f;
        renderer::FrameRenderer frame(*context, shaders, {.cascades = 0}, {.clear_color = {0, 0, 0, 1}});

        const auto render = [&](const animation::Model& model) {
            engine::SkinnedModel gpu(*context, model);
            auto palettes = engine::make_palettes(model);
            animation::Animator animator(model);
            animation::AnimatorInput input;
            input.base = {0, 0.3f, animation::Wrap::loop};
            animator.update(input);
            engine::compute_palettes(model, animator.models(), palettes);
            engine::RenderTarget target(192, 192);
            target.bind();
            const renderer::Character character{&gpu, &palettes};
            frame.render({.camera = camera, .width = 192, .height = 192, .characters = {&character, 1}});
            return target.read();
        };
        const raster::Image a = render(whole), b = render(split);
        std::filesystem::create_directories(SINEW_TEST_OUT);
        engine::save_image(b, std::string(SINEW_TEST_OUT) + "/palette_split_" + std::string(engine::api_name(api)) + ".png");
        std::size_t drawn = 0;
        for (std::size_t i = 0; i < a.rgba.size(); i += 4) drawn += a.rgba[i] + a.rgba[i + 1] + a.rgba[i + 2] > 0;
        EXPECT_GT(drawn, a.rgba.size() / 4 / 20) << "the model covers a good part of the frame";
        // Same triangles, same palette matrices: the frames match but for rounding in the blend.
        const auto c = tooling::compare_images(b, a, tooling::CompareThresholds{2.0 / 255.0, 0.1, 0.25});
        EXPECT_TRUE(tooling::passes(c, {2.0 / 255.0, 0.1, 0.25}))
            << engine::api_name(api) << ": " << c.failing_pixels << " pixels differ, max " << c.max_error;
        EXPECT_EQ(context->error_count(), 0);
    }
}

}  // namespace
