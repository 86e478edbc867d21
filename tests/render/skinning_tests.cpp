// The GPU skins exactly where the CPU reference does: positions and normals captured from the
// vertex stage by transform feedback against SkinningJob, on both APIs, by both methods (linear
// blend and dual quaternions), for the demo character and real files, at several times, and
// again with every joint scaled. Tolerance 1e-4 of the bounding-box diagonal for positions
// (float rounding of a 4-term blend, far below a pixel), 1e-4 for the unit normals. Then the
// candy-wrapper case: a twisted tube that linear blend collapses and dual quaternions keep.
#include <sinew/animation/animator.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/skinning.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/import/load.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/raster/text.hpp>
#include <sinew/renderer/frame_renderer.hpp>
#include <sinew/tooling/image_compare.hpp>
#include <sinew/tooling/skinning_capture.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <functional>
#include <limits>

#include "../worst.hpp"

namespace {

using namespace sinew;

struct Case {
    std::string model;  // path under the assimp models, or "demo"
    engine::Api api;
    animation::SkinningMethod method;
};

const char* method_name(animation::SkinningMethod method) {
    return method == animation::SkinningMethod::linear ? "linear" : "dq";
}

void PrintTo(const Case& c, std::ostream* os) {
    *os << c.model << " on " << engine::api_name(c.api) << ", " << method_name(c.method);
}

animation::Model load(const std::string& name, std::size_t palette_limit = 1024) {
    if (name == "demo") return demo::make_character();
    import::Options options;
    options.max_palette_joints = palette_limit;
    return import::load(std::string(SINEW_ASSIMP_MODELS) + "/" + name, options);
}

// CPU reference for one mesh: its palette as mat4 (and as DualQuat) and the skinning job,
// positions and unit normals.
struct CpuSkinned {
    std::vector<glm::vec3> positions, normals;
};
CpuSkinned cpu_skin(const animation::SkinnedMesh& mesh, std::span<const glm::mat4> joint_models,
                    animation::SkinningMethod method = animation::SkinningMethod::linear) {
    std::vector<glm::mat4> palette(mesh.joints.size());
    animation::PaletteJob palette_job;
    palette_job.models = joint_models;
    palette_job.joints = mesh.joints;
    palette_job.inverse_bind = mesh.inverse_bind;
    palette_job.palette = palette;
    EXPECT_TRUE(palette_job.run());
    std::vector<animation::DualQuat> dqs(palette.size());
    EXPECT_TRUE(animation::to_dual_quaternions(palette, dqs));
    CpuSkinned out{std::vector<glm::vec3>(mesh.vertex_count()), std::vector<glm::vec3>(mesh.vertex_count())};
    animation::SkinningJob job;
    job.method = method;
    job.palette = palette;
    job.dual_quaternions = dqs;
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
    const auto& [name, api, method] = GetParam();
    engine::ContextDesc desc;
    desc.api = api;
    auto context = platform::create_headless_context(desc);
    const engine::ShaderLibrary shaders;
    const animation::Model model = load(name);
    engine::SkinnedModel gpu(*context, model, method);
    const tooling::SkinningCapture capture(shaders, api, gpu);
    auto palettes = engine::make_palettes(model, method);
    animation::Animator animator(model);
    // Surfaceless EGL has no default framebuffer; draws need a complete one even when nothing
    // is rasterized.
    engine::RenderTarget target(4, 4);
    target.bind();

    const float duration = model.clips.empty() ? 0.0f : model.clips[0].duration();
    std::vector<glm::mat4> joint_models;
    for (const bool scaled : {false, true})
    for (float fraction : {0.0f, 0.27f, 0.5f, 0.83f}) {
        SCOPED_TRACE(scaled ? "every joint scaled" : "as animated");
        animation::AnimatorInput input;
        input.base = {model.clips.empty() ? -1 : 0, fraction * duration, animation::Wrap::loop};
        animator.update(input);
        joint_models.assign(animator.models().begin(), animator.models().end());
        // The scaled-joint case: each joint's matrix scaled in its own frame, uniformly for some
        // and along its axes for others (positive: a blend through a mirror has no stable normal).
        if (scaled)
            for (std::size_t j = 0; j < joint_models.size(); ++j) {
                const float a = float(j);
                const glm::vec3 s = j % 3 == 0 ? glm::vec3(1.0f + 0.3f * std::sin(a))
                                               : glm::vec3(1.0f + 0.35f * std::sin(a), 1.0f, 1.0f + 0.25f * std::cos(a));
                joint_models[j] = joint_models[j] * glm::scale(glm::mat4(1.0f), s);
            }
        engine::compute_palettes(model, joint_models, palettes);
        for (std::size_t m = 0; m < model.meshes.size(); ++m) {
            const CpuSkinned cpu = cpu_skin(model.meshes[m], joint_models, method);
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
                worst = sinew::test::worse(worst, glm::length(gpu_skinned.positions[v] - cpu.positions[v]));
                // Both sides are unit normals of the same cofactor transform; a vertex whose
                // blended matrix is singular has none (the CPU leaves it zero).
                if (glm::length(cpu.normals[v]) < 0.5f) continue;
                ++compared_normals;
                worst_normal = sinew::test::worse(worst_normal, glm::length(gpu_skinned.normals[v] - cpu.normals[v]));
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
        for (auto api : {engine::Api::gl33, engine::Api::gles30})
            for (auto method : {animation::SkinningMethod::linear, animation::SkinningMethod::dual_quaternion})
                out.push_back({model, api, method});
    return out;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
    std::string name = info.param.model + "_" + std::string(engine::api_name(info.param.api)) + "_" +
                       method_name(info.param.method);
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

namespace {

// The candy-wrapper case: a tube along y of radius 0.3 from y = -1 to 1 and two joints, the
// root at the bottom and the twist joint at the middle, the twist joint's weight rising
// smoothly from 0 at y = -0.5 to 1 at y = 0.5. Twisting that joint about the tube's axis, linear
// blend averages the two rotations' images of each vertex, a chord of its circle: at 180
// degrees the middle ring (half and half) falls onto the axis. Dual quaternions blend the
// rotations themselves (90 degrees for the middle ring), so the ring keeps its radius. Two
// meshes of alternate stripes in two colours make the twist visible in a picture too.
constexpr float tube_radius = 0.3f;
constexpr int tube_rings = 41;  // ring 20 is the middle, y = 0
constexpr int tube_sectors = 24;

animation::Model candy_wrapper() {
    animation::Model model;
    model.source = "candy_wrapper";
    animation::Transform root, twist;
    root.translation = {0, -1, 0};
    twist.translation = {0, 1, 0};  // the middle, from the root
    model.skeleton = animation::Skeleton({"root", "twist"}, {animation::Skeleton::no_parent, 0}, {root, twist});
    model.materials.resize(2);
    model.materials[0].name = "orange";
    model.materials[0].base_color = {0.95f, 0.42f, 0.08f, 1.0f};
    model.materials[1].name = "cream";
    model.materials[1].base_color = {0.92f, 0.88f, 0.78f, 1.0f};
    for (int stripe = 0; stripe < 2; ++stripe) {
        animation::SkinnedMesh mesh;
        mesh.name = stripe ? "odd stripes" : "even stripes";
        mesh.material = stripe;
        mesh.joints = {0, 1};
        // Bind pose: the root at y = -1, the twist joint at the origin.
        mesh.inverse_bind = {glm::translate(glm::mat4(1.0f), {0, 1, 0}), glm::mat4(1.0f)};
        for (int sector = stripe; sector < tube_sectors; sector += 2) {
            const auto base = std::uint32_t(mesh.positions.size());
            for (int ring = 0; ring < tube_rings; ++ring) {
                const float y = -1.0f + 2.0f * float(ring) / float(tube_rings - 1);
                const float t = glm::clamp(y + 0.5f, 0.0f, 1.0f);
                const float w = t * t * (3.0f - 2.0f * t);  // the twist joint's weight
                for (int side = 0; side < 2; ++side) {
                    const float a = 2.0f * 3.14159265f * float(sector + side) / float(tube_sectors);
                    const glm::vec3 out(std::cos(a), 0.0f, std::sin(a));
                    mesh.positions.push_back(out * tube_radius + glm::vec3(0, y, 0));
                    mesh.normals.push_back(out);
                    mesh.uvs.emplace_back(0.0f);
                    // Largest weight first, as imported meshes have them.
                    if (w >= 0.5f) {
                        mesh.joint_slots.emplace_back(1, 0, 0, 0);
                        mesh.weights.emplace_back(w, 1.0f - w, 0.0f, 0.0f);
                    } else {
                        mesh.joint_slots.emplace_back(0, 1, 0, 0);
                        mesh.weights.emplace_back(1.0f - w, w, 0.0f, 0.0f);
                    }
                }
            }
            // Counter-clockwise seen from outside.
            for (std::uint32_t ring = 0; ring + 1 < std::uint32_t(tube_rings); ++ring) {
                const std::uint32_t a = base + 2 * ring, b = a + 1, c = a + 2, d = a + 3;
                mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
            }
        }
        model.meshes.push_back(std::move(mesh));
    }
    return model;
}

// The joints' model matrices with the twist joint turned by `degrees` about the tube's axis.
std::vector<glm::mat4> twisted(float degrees) {
    const glm::mat4 root = glm::translate(glm::mat4(1.0f), {0, -1, 0});
    return {root, root * glm::translate(glm::mat4(1.0f), {0, 1, 0}) *
                      glm::mat4_cast(glm::angleAxis(glm::radians(degrees), glm::vec3(0, 1, 0)))};
}

// Smallest and largest distance from the axis of the middle ring's skinned vertices.
struct Radii {
    float min = std::numeric_limits<float>::max(), max = 0.0f;
};
Radii middle_ring(const animation::SkinnedMesh& mesh, std::span<const glm::vec3> skinned) {
    Radii r;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.positions[v].y != 0.0f) continue;
        const float d = glm::length(glm::vec2(skinned[v].x, skinned[v].z));
        r.min = std::min(r.min, d);
        r.max = std::max(r.max, d);
    }
    return r;
}

// What each method must do to the middle ring: linear's chord, |cos(angle / 2)| of the radius
// (0.707 at 90 degrees, 0 at 180), dual quaternions' full radius; both within 2% of it.
void expect_middle_ring(const Radii& r, animation::SkinningMethod method, float degrees, const std::string& where) {
    const float expected = method == animation::SkinningMethod::linear
                               ? tube_radius * std::abs(std::cos(glm::radians(degrees) * 0.5f))
                               : tube_radius;
    const float tolerance = 0.02f * tube_radius;
    EXPECT_NEAR(r.min, expected, tolerance) << where;
    EXPECT_NEAR(r.max, expected, tolerance) << where;
}

// A context of one API with the tube on the GPU both ways, each with palettes for its method.
struct BothMethods {
    static engine::ContextDesc of(engine::Api api) {
        engine::ContextDesc desc;
        desc.api = api;
        return desc;
    }
    BothMethods(engine::Api api, const animation::Model& model)
        : context(platform::create_headless_context(of(api))),
          linear(*context, model, animation::SkinningMethod::linear),
          dq(*context, model, animation::SkinningMethod::dual_quaternion),
          linear_palettes(engine::make_palettes(model, animation::SkinningMethod::linear)),
          dq_palettes(engine::make_palettes(model, animation::SkinningMethod::dual_quaternion)) {}
    std::unique_ptr<engine::Context> context;
    const engine::ShaderLibrary shaders;
    const engine::SkinnedModel linear, dq;
    engine::ModelPalettes linear_palettes, dq_palettes;
};

TEST(CandyWrapper, LinearCollapsesTheTwistedMiddleDualQuaternionsKeepIt) {
    const animation::Model model = candy_wrapper();
    ASSERT_EQ(model.meshes.size(), 2u);
    for (const float degrees : {90.0f, 180.0f}) {
        const std::vector<glm::mat4> joints = twisted(degrees);
        for (const auto method : {animation::SkinningMethod::linear, animation::SkinningMethod::dual_quaternion})
            for (std::size_t m = 0; m < model.meshes.size(); ++m) {
                const CpuSkinned cpu = cpu_skin(model.meshes[m], joints, method);
                expect_middle_ring(middle_ring(model.meshes[m], cpu.positions), method, degrees,
                                   "CPU, " + std::string(method_name(method)) + ", " + std::to_string(degrees) + " degrees");
            }
    }

    for (const auto api : {engine::Api::gl33, engine::Api::gles30}) {
        BothMethods gpus(api, model);
        auto& context = gpus.context;
        const engine::ShaderLibrary& shaders = gpus.shaders;
        const engine::SkinnedModel &linear = gpus.linear, &dq = gpus.dq;
        engine::ModelPalettes &linear_palettes = gpus.linear_palettes, &dq_palettes = gpus.dq_palettes;

        // On the GPU, captured by transform feedback: the same radii.
        {
            engine::RenderTarget target(4, 4);
            target.bind();
            for (const float degrees : {90.0f, 180.0f}) {
                const std::vector<glm::mat4> joints = twisted(degrees);
                for (const engine::SkinnedModel* gpu : {&linear, &dq}) {
                    auto& palettes = gpu == &linear ? linear_palettes : dq_palettes;
                    engine::compute_palettes(model, joints, palettes);
                    const tooling::SkinningCapture capture(shaders, api, *gpu);
                    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
                        const auto skinned = capture.skin(palettes, m);
                        expect_middle_ring(middle_ring(model.meshes[m], skinned.positions), gpu->method(), degrees,
                                           "GPU " + std::string(engine::api_name(api)) + ", " +
                                               method_name(gpu->method()) + ", " + std::to_string(degrees) + " degrees");
                        // The renderer's box for the method holds what the GPU drew.
                        const animation::Aabb box = animation::skinned_bounds(gpu->parts()[m].slot_bounds,
                                                                              palettes.meshes[m], palettes.method);
                        for (const glm::vec3& p : skinned.positions)
                            ASSERT_TRUE(glm::all(glm::greaterThanEqual(p, box.min)) && glm::all(glm::lessThanEqual(p, box.max)))
                                << method_name(gpu->method()) << " vertex outside its box";
                    }
                }
            }
        }

        // Side by side at 180 degrees, linear on the left, dual quaternions on the right, lit, seen
        // from a little above so the pinch shows.
        const std::vector<glm::mat4> joints = twisted(180.0f);
        engine::compute_palettes(model, joints, linear_palettes);
        engine::compute_palettes(model, joints, dq_palettes);
        constexpr int width = 480, height = 360;
        const glm::vec3 left(-0.6f, 0, 0), right(0.6f, 0, 0);
        engine::Camera camera;
        camera.position = {0.0f, 1.1f, 3.6f};
        camera.target = {0.0f, 0.0f, 0.0f};
        camera.near_plane = 0.5f;
        camera.far_plane = 10.0f;
        const glm::vec4 background{0.16f, 0.17f, 0.2f, 1.0f};
        renderer::FrameRenderer frame(*context, shaders, {.cascades = 0}, {.clear_color = background});
        const renderer::Character characters[] = {
            {&linear, &linear_palettes, glm::translate(glm::mat4(1.0f), left)},
            {&dq, &dq_palettes, glm::translate(glm::mat4(1.0f), right)},
        };
        engine::RenderTarget target(width, height);
        target.bind();
        renderer::Light light;
        light.position = {-2.0f, 3.0f, 5.0f};
        frame.render({.camera = camera, .light = light, .width = width, .height = height, .characters = characters});
        const raster::Image image = target.read();

        // In the picture: the tube's width at the middle's row against its width near the top,
        // each tube in its half of the frame.
        const glm::mat4 view_projection = camera.view_projection(float(width) / float(height));
        const auto row_of = [&](const glm::vec3& p) {
            const glm::vec4 clip = view_projection * glm::vec4(p, 1.0f);
            return int((0.5f - 0.5f * clip.y / clip.w) * float(height));
        };
        const auto covered = [&](int row, int from, int to) {
            int n = 0;
            for (int x = from; x < to; ++x) {
                const std::uint8_t* px = &image.rgba[(std::size_t(row) * width + std::size_t(x)) * 4];
                n += std::abs(int(px[0]) - int(background.r * 255.0f + 0.5f)) > 8 ||
                     std::abs(int(px[2]) - int(background.b * 255.0f + 0.5f)) > 8;
            }
            return n;
        };
        const int middle_row = row_of(left), top_row = row_of(left + glm::vec3(0, 0.8f, 0));
        const int linear_middle = covered(middle_row, 0, width / 2), linear_top = covered(top_row, 0, width / 2);
        const int dq_middle = covered(middle_row, width / 2, width), dq_top = covered(top_row, width / 2, width);
        EXPECT_GT(linear_top, 40) << "the tube is in the frame";
        EXPECT_LT(linear_middle, linear_top / 3) << engine::api_name(api) << ": linear's middle is pinched";
        EXPECT_GT(dq_middle, dq_top * 9 / 10) << engine::api_name(api) << ": the dual-quaternion tube keeps its width";

        // Labelled below the tubes (after the measuring), for the picture in docs/images.
        raster::Image labelled = image;
        const raster::Color ink{220, 220, 225, 255};
        for (const auto& [text, x] : {std::pair{"linear blend", width / 4}, std::pair{"dual quaternions", 3 * width / 4}})
            raster::draw_text(labelled, x - raster::text_width(text, 2) / 2, height - 36, text, ink, 2);
        std::filesystem::create_directories(SINEW_TEST_OUT);
        engine::save_image(labelled, std::string(SINEW_TEST_OUT) + "/candy_wrapper_" + std::string(engine::api_name(api)) + ".png");
        EXPECT_EQ(context->error_count(), 0);
    }
}

// The shadows skin as the lit pass does: the two tubes lie along x above a ground plane, the
// sun straight above, and the shadow each casts is measured across its width on the ground,
// under the middle and near the end: linear's is pinched, dual quaternions' is not. (A depth
// program that skinned dual-quaternion palettes as matrices would throw the shadow elsewhere.)
TEST(CandyWrapper, ShadowsSkinByTheModelsMethod) {
    const animation::Model model = candy_wrapper();
    for (const auto api : {engine::Api::gl33, engine::Api::gles30}) {
        BothMethods gpus(api, model);
        auto& context = gpus.context;
        const engine::ShaderLibrary& shaders = gpus.shaders;
        const engine::SkinnedModel &linear = gpus.linear, &dq = gpus.dq;
        engine::ModelPalettes &linear_palettes = gpus.linear_palettes, &dq_palettes = gpus.dq_palettes;
        engine::compute_palettes(model, twisted(180.0f), linear_palettes);
        engine::compute_palettes(model, twisted(180.0f), dq_palettes);
        const engine::Mesh ground = engine::upload(engine::make_plane(3.0f));
        // Lying along x, 1.2 above the ground, one each side of x = 0.
        const auto lying = [](float x) {
            return glm::translate(glm::mat4(1.0f), {x, 1.2f, 0.0f}) *
                   glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(0, 0, 1));
        };
        const renderer::Character characters[] = {{&linear, &linear_palettes, lying(-1.3f)}, {&dq, &dq_palettes, lying(1.3f)}};
        renderer::StaticMesh floor;
        floor.mesh = &ground;
        floor.bounds = {{-3, 0, -3}, {3, 0, 3}};
        constexpr int width = 480, height = 320;
        renderer::Frame frame;
        frame.camera.position = {0.0f, 2.6f, 4.2f};
        frame.camera.target = {0.0f, 0.3f, 0.0f};
        frame.light.position = {0.0f, 20.0f, 0.0f};
        frame.light.direction = {0.0f, -1.0f, 0.0f};
        frame.width = width;
        frame.height = height;
        frame.characters = characters;
        frame.meshes = {&floor, 1};
        renderer::FrameRenderer renderer(*context, shaders, {.cascades = 1, .resolution = 2048});
        engine::RenderTarget target(width, height);
        target.bind();
        renderer.render(frame);
        const raster::Image image = target.read();
        std::filesystem::create_directories(SINEW_TEST_OUT);
        engine::save_image(image, std::string(SINEW_TEST_OUT) + "/candy_wrapper_shadows_" + std::string(engine::api_name(api)) + ".png");

        const glm::mat4 view_projection = frame.camera.view_projection(float(width) / float(height));
        const auto luminance = [&](const glm::vec3& world) {
            const glm::vec4 clip = view_projection * glm::vec4(world, 1.0f);
            const int x = int((clip.x / clip.w * 0.5f + 0.5f) * float(width));
            const int y = int((0.5f - clip.y / clip.w * 0.5f) * float(height));
            EXPECT_TRUE(x >= 0 && y >= 0 && x < width && y < height) << "check point off screen";
            const auto* p = image.pixel(std::clamp(x, 0, width - 1), std::clamp(y, 0, height - 1));
            return (0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]) / 255.0f;
        };
        // The ground's shadowed width (in 1 cm samples across z) under a point of a tube's axis:
        // darker than halfway from the open ground to the shadow under the tube's end.
        const auto shadow_width = [&](float x, float end) {
            const float open = luminance({x, 0.0f, 1.2f}), umbra = luminance({end, 0.0f, 0.0f});
            EXPECT_GT(open - umbra, 0.2f) << engine::api_name(api) << ": the tube's end shadows the ground";
            int shadowed = 0;
            for (int i = -60; i <= 60; ++i) shadowed += luminance({x, 0.0f, 0.01f * float(i)}) < 0.5f * (open + umbra);
            return shadowed;
        };
        const int linear_middle = shadow_width(-1.3f, -2.1f), linear_end = shadow_width(-2.1f, -2.1f);
        const int dq_middle = shadow_width(1.3f, 2.1f), dq_end = shadow_width(2.1f, 2.1f);
        EXPECT_GT(linear_end, 40) << engine::api_name(api) << ": the tube shadows the ground (2 r = 60 samples)";
        EXPECT_LT(linear_middle, linear_end / 3) << engine::api_name(api) << ": linear's shadow is pinched";
        EXPECT_GT(dq_middle, dq_end * 9 / 10) << engine::api_name(api) << ": the dual-quaternion tube's shadow keeps its width";
        EXPECT_EQ(context->error_count(), 0);
    }
}

// Palettes that do not suit the model they are drawn with (made for the other method, or for
// another model) are one sinew::Error line wherever they are drawn, before anything is drawn
// with them: the frame renderer, draw_with, the capture.
TEST(CandyWrapper, PalettesThatDoNotSuitTheModelAreOneClearError) {
    engine::ContextDesc desc;
    desc.api = engine::Api::gl33;
    auto context = platform::create_headless_context(desc);
    const engine::ShaderLibrary shaders;
    const animation::Model model = candy_wrapper(), other = demo::make_character();
    const engine::SkinnedModel dq(*context, model, animation::SkinningMethod::dual_quaternion);
    auto linear_palettes = engine::make_palettes(model);
    auto other_palettes = engine::make_palettes(other, animation::SkinningMethod::dual_quaternion);
    engine::compute_palettes(model, twisted(90.0f), linear_palettes);
    engine::RenderTarget target(16, 16);
    target.bind();
    renderer::FrameRenderer frame(*context, shaders, {.cascades = 2, .resolution = 256});
    const tooling::SkinningCapture capture(shaders, engine::Api::gl33, dq);
    const engine::Program flat = engine::build_program(shaders, engine::Api::gl33,
                                                       {"skinned.vert", "color.frag", dq.skinning_defines()});
    flat.use();
    const auto refused = [](const std::function<void()>& draw, const std::string& expected) {
        try {
            draw();
            ADD_FAILURE() << "accepted: " << expected;
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(expected), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    };
    const std::string wrong_method =
        "skinning: candy_wrapper: palettes made for linear skinning, the model draws with dual-quaternion";
    const std::string wrong_model = "skinning: candy_wrapper: the palettes were made for another model";
    for (const engine::ModelPalettes* palettes : {&linear_palettes, &other_palettes}) {
        const std::string& expected = palettes == &linear_palettes ? wrong_method : wrong_model;
        const renderer::Character character{&dq, palettes};
        refused([&] { frame.render({.width = 16, .height = 16, .characters = {&character, 1}}); }, expected);
        refused([&] { dq.draw_with(engine::SkinningUniforms(flat), *palettes, glm::mat4(1.0f)); }, expected);
        refused([&] { (void)capture.skin(*palettes, 0); }, expected);
    }
    EXPECT_EQ(context->error_count(), 0);
}

}  // namespace
