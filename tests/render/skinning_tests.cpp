// The GPU skins exactly where the CPU reference does: positions captured from the vertex
// stage by transform feedback against SkinningJob, on both APIs, for the demo character and
// real files, at several times. Tolerance 1e-4 of the bounding-box diagonal (float rounding
// of a 4-term blend, far below a pixel).
#include <sinew/animation/animator.hpp>
#include <sinew/animation/demo_character.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/skinning.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/import/load.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace {

using namespace sinew;

struct Case {
    std::string model;  // path under the assimp models, or "demo"
    engine::Api api;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.model << " on " << engine::api_name(c.api); }

animation::Model load(const std::string& name, std::size_t palette_limit = 1024) {
    if (name == "demo") return animation::make_demo_character();
    import::Options options;
    options.max_palette_joints = palette_limit;
    return import::load(std::string(SINEW_ASSIMP_MODELS) + "/" + name, options);
}

// CPU reference for one mesh: its palette as mat4 and the linear skinning job.
std::vector<glm::vec3> cpu_skin(const animation::SkinnedMesh& mesh, std::span<const glm::mat4> joint_models) {
    std::vector<glm::mat4> palette(mesh.joints.size());
    animation::PaletteJob palette_job;
    palette_job.models = joint_models;
    palette_job.joints = mesh.joints;
    palette_job.inverse_bind = mesh.inverse_bind;
    palette_job.palette = palette;
    EXPECT_TRUE(palette_job.run());
    std::vector<glm::vec3> out(mesh.vertex_count());
    animation::SkinningJob job;
    job.palette = palette;
    job.joint_slots = mesh.joint_slots;
    job.weights = mesh.weights;
    job.positions = mesh.positions;
    job.out_positions = out;
    EXPECT_TRUE(job.run());
    return out;
}

class GpuSkinning : public ::testing::TestWithParam<Case> {};

TEST_P(GpuSkinning, TransformFeedbackMatchesCpuSkinning) {
    const auto& [name, api] = GetParam();
    engine::ContextDesc desc;
    desc.api = api;
    auto context = engine::create_headless_context(desc);
    const engine::ShaderLibrary shaders;
    const animation::Model model = load(name);
    engine::SkinnedModel gpu(*context, shaders, model);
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
            const auto cpu = cpu_skin(model.meshes[m], animator.models());
            const auto captured = gpu.capture_positions(palettes, m);
            ASSERT_EQ(captured.size(), cpu.size());
            glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
            for (const auto& p : cpu) {
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
            }
            const float tolerance = 1e-4f * std::max(glm::length(hi - lo), 1e-6f);
            float worst = 0.0f;
            for (std::size_t v = 0; v < cpu.size(); ++v) worst = std::max(worst, glm::length(captured[v] - cpu[v]));
            EXPECT_LE(worst, tolerance) << "mesh " << m << " '" << model.meshes[m].name << "' at " << fraction * duration
                                        << " s: worst vertex off by " << worst;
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
