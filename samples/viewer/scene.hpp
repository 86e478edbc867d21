#pragma once
// The scene `sinew render`, `sinew view` and `sinew validate` draw: a model (a file, or the
// demo character) playing a clip on a checkered ground plane, lit by one light, framed by a
// camera that fits the model's animated bounds.
#include "../common/cli.hpp"
#include "../common/framing.hpp"

#include <sinew/animation/animator.hpp>
#include <sinew/animation/bounds.hpp>
#include <sinew/animation/model.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/engine/texture.hpp>
#include <sinew/renderer/frame_renderer.hpp>

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace sinew::viewer {

struct SceneOptions {
    std::string model;  // a file; empty for the demo character
    std::string clip;   // name or index; empty: the first clip (or the rest pose without clips)
    std::optional<glm::vec3> camera;  // position; empty: framed automatically
    bool skeleton = false;             // draw the joints as lines over the model

    // Cascaded shadows: 0 cascades is none. The demo gets static casters (boxes at increasing
    // distance) and a long ground whenever it has shadows, or with `casters`.
    int cascades = 0;
    float lambda = 0.75f;
    int shadow_size = 2048;
    bool stable = true;
    bool casters = false;
    int pcf_radius = 0;  // compiled into the lit programs (shadows::shadow_defines)
    enum class Show { lit, cascades, shadowmaps } show = Show::lit;
};

using Bounds = samples::Bounds;

// Parses `--demo` or a positional MODEL, `--clip`, `--camera auto|x,y,z`, `--skeleton`,
// `--cascades M --lambda L --shadow-size R --pcf R --show lit|cascades|shadowmaps --unstable
// --casters`.
SceneOptions parse_scene_options(cli::Args& args);

// The sample's content drawn through the library's frame renderer: the model and its animator,
// the ground, the demo's boxes, the camera framing and the light. The frame itself (culling,
// depth passes, lit pass, views) is renderer::FrameRenderer's.
class Scene {
public:
    Scene(engine::Context& context, const engine::ShaderLibrary& shaders, const SceneOptions& options);

    void draw(float seconds, int width, int height);  // into the bound framebuffer
    // The same with a full animator input (cross-fades, layers), for the interactive viewer.
    void draw(const animation::AnimatorInput& input, int width, int height);
    void set_camera(const engine::Camera& camera) { camera_ = camera; }
    void set_skeleton_visible(bool visible);
    // Lines instead of filled triangles for the model (desktop GL only: GLES has no polygon mode).
    void set_wireframe(bool wireframe);
    // Leaves the model out of draw() (the ground alone), for checks that need the background.
    void set_model_visible(bool visible) { model_visible_ = visible; }
    // Pixel (x right, y down from the top) where a world point lands in a frame of that size.
    glm::vec2 project(const glm::vec3& world, int width, int height) const;
    engine::Camera camera() const { return camera_; }
    const animation::Model& model() const { return model_; }
    const Bounds& bounds() const { return bounds_; }
    int clip() const { return clip_; }
    // The pose of the last draw: model-space joint matrices.
    std::span<const glm::mat4> joint_models() const { return animator_.models(); }

    renderer::FrameRenderer& renderer() { return renderer_; }
    const renderer::FrameRenderer& renderer() const { return renderer_; }
    bool has_shadows() const { return renderer_.has_shadows(); }
    const shadows::CascadeSet& cascades() const { return renderer_.cascades(); }
    raster::Image shadow_maps_image(int cell_size) const { return renderer_.shadow_maps_image(cell_size); }
    // New shadow settings for a scene built with shadows (nothing happens without them).
    void configure_shadows(const renderer::ShadowSettings& settings);
    void set_show_cascades(bool show);

private:
    animation::Model model_;
    int clip_ = -1;
    Bounds bounds_;
    engine::Camera camera_;
    glm::vec3 light_position_{0.0f};
    animation::Animator animator_;
    engine::SkinnedModel skinned_;
    engine::ModelPalettes palettes_;
    engine::Mesh ground_;
    engine::Mesh box_;
    engine::Texture ground_texture_;
    std::vector<renderer::StaticMesh> statics_;  // the boxes, then the ground
    shadows::Aabb scene_bounds_;                 // casters and receivers
    renderer::FrameRenderer renderer_;
    bool model_visible_ = true;
};

using samples::find_clip;

}  // namespace sinew::viewer
