#pragma once
// The scene `sinew render`, `sinew view` and `sinew validate` draw: a model (a file, or the
// demo character) playing a clip on a checkered ground plane, lit by one light, framed by a
// camera that fits the model's animated bounds.
#include "../common/cli.hpp"
#include "../common/framing.hpp"

#include <sinew/animation/animator.hpp>
#include <sinew/animation/bounds.hpp>
#include <sinew/animation/foot_placement.hpp>
#include <sinew/animation/root_motion.hpp>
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
    animation::SkinningMethod skinning = animation::SkinningMethod::linear;  // how the GPU skins

    // Cascaded shadows: 0 cascades is none. The demo gets static casters (boxes at increasing
    // distance) and a long ground whenever it has shadows, or with `casters`.
    int cascades = 0;
    float lambda = 0.75f;
    int shadow_size = 2048;
    bool stable = true;
    bool casters = false;
    int pcf_radius = 0;  // compiled into the lit programs (shadows::shadow_defines)
    int shadow_cache = 1;          // far cascades drawn at most every N frames (ShadowSettings::cache_interval)
    float pcss_light_size = 0.0f;  // > 0: PCSS soft shadows with this light size
    std::string shadow_flag;       // the first of the flags above that was given, or empty
    enum class Show { lit, cascades, shadowmaps, texel_density } show = Show::lit;
    // The demo walks across the ground with its root motion (over a step, feet placed on what
    // is under them, head and spine turned to a moving target), the camera following.
    bool motion = false;
    // --retarget SOURCE [--map MAP.json]: the model plays SOURCE's clip `retarget_clip` (what
    // --clip named), retargeted onto its skeleton (retarget_file.hpp).
    std::string retarget;
    std::string map;
    std::string retarget_clip;
};

using Bounds = samples::Bounds;

// Parses `--demo` or a positional MODEL, `--clip`, `--camera auto|x,y,z`, `--skeleton`,
// `--skinning linear|dq`,
// `--cascades M --lambda L --shadow-size R --pcf R --show lit|cascades|shadowmaps|texel-density
// --shadow-cache N --pcss SIZE --unstable
// --casters`, `--motion` (demo only), `--retarget SOURCE [--map MAP.json]`.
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
    // What draw() does before it renders: the pose (and with --motion the character's place,
    // its feet, its look and the camera) for that input.
    void animate(const animation::AnimatorInput& input);
    // With --motion the camera follows the character: `camera` is then taken relative to it.
    void set_camera(const engine::Camera& camera) { camera_ = base_camera_ = camera; }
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
    const shadows::Aabb& scene_bounds() const { return scene_bounds_; }  // what casts or receives
    int clip() const { return clip_; }
    // The pose of the last draw: model-space joint matrices (after foot placement and look-at
    // with --motion).
    std::span<const glm::mat4> joint_models() const {
        return motion_ ? std::span<const glm::mat4>(models_) : animator_.models();
    }
    // With --motion: whether the feet are placed and the head and spine turned (both on).
    void set_motion_parts(bool foot_placement, bool look_at) {
        foot_placement_ = foot_placement;
        look_at_ = look_at;
    }
    bool motion() const { return motion_; }
    // Where the character stands (world from model space) and what it looks at, last draw.
    const glm::mat4& character_world() const { return world_; }
    glm::vec3 look_target() const { return look_target_; }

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
    std::vector<animation::MotionTrack> motions_;  // per clip; with --motion the walk's
    animation::Animator animator_;
    engine::SkinnedModel skinned_;
    engine::ModelPalettes palettes_;
    std::vector<engine::Mesh> ground_;  // the ground's tiles
    engine::Mesh box_;
    engine::Texture ground_texture_;
    std::vector<renderer::StaticMesh> statics_;  // the boxes, then the ground's tiles
    shadows::Aabb scene_bounds_;                 // casters and receivers
    renderer::FrameRenderer renderer_;
    bool model_visible_ = true;

    // --motion: root motion, foot placement and look-at on top of the animator's pose.
    void apply_motion(float seconds);
    float ground_height(glm::vec3 world) const;
    // Where the walk has taken the character by `seconds` (root motion and the turn).
    animation::Motion path(float seconds);
    bool motion_ = false;
    bool foot_placement_ = true, look_at_ = true;
    glm::vec3 start_{0.0f};
    // The path integrated on a fixed 1/60 s grid, so a frame's place does not depend on which
    // frames came before: the last grid point reached and the motion up to it.
    int path_steps_ = 0;
    animation::Motion path_{};
    engine::Camera base_camera_;
    glm::mat4 world_{1.0f};
    glm::vec3 look_target_{0.0f};
    std::size_t marker_ = 0;  // the look target's box in statics_
    std::vector<animation::Transform> locals_;
    std::vector<glm::mat4> models_;
    std::vector<animation::LegChain> legs_;
    std::vector<std::int32_t> toes_;
    std::vector<std::int32_t> look_chain_;
    std::vector<float> look_weights_;
    std::int32_t pelvis_ = -1;
};

using samples::find_clip;

}  // namespace sinew::viewer
