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
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/engine/texture.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_map.hpp>
#include <sinew/shadows/shadow_map_view.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>

#include <glm/glm.hpp>

#include <memory>
#include <optional>
#include <array>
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

class Scene {
public:
    Scene(engine::Context& context, const engine::ShaderLibrary& shaders, const SceneOptions& options);

    void draw(float seconds, int width, int height);  // into the bound framebuffer
    // The same with a full animator input (cross-fades, layers), for the interactive viewer.
    void draw(const animation::AnimatorInput& input, int width, int height);
    void set_camera(const engine::Camera& camera) { camera_ = camera; }
    void set_skeleton_visible(bool visible) { skeleton_visible_ = visible; }
    // Lines instead of filled triangles for the model (desktop GL only: GLES has no polygon mode).
    void set_wireframe(bool wireframe) { wireframe_ = wireframe; }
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

    // Shadows of the last draw: the cascades, the depth layers as one image (--show
    // shadowmaps), and the casters each cascade drew.
    bool has_shadows() const { return maps_ != nullptr; }
    const shadows::CascadeSet& cascades() const { return cascade_set_; }
    engine::Image shadow_maps_image(int cell_size) const;
    struct CascadeStats {
        int draws = 0;
        std::size_t triangles = 0;
    };
    std::span<const CascadeStats> cascade_stats() const { return {stats_.data(), std::size_t(cascade_set_.count)}; }
    // Changes the cascades (count and resolution reallocate the maps), the bias and the
    // sampling of a scene built with shadows (a new PCF radius rebuilds the lit programs); does
    // nothing without them.
    void configure_shadows(const shadows::CascadeSettings& settings, const shadows::DepthBias& bias,
                           const shadows::ShadowSampling& sampling, int pcf_radius);
    // The cascade tint over the lit frame (--show cascades); rebuilds the lit programs.
    void set_show_cascades(bool show);
    const shadows::CascadeSettings& shadow_settings() const { return shadow_settings_; }
    const shadows::DepthBias& shadow_bias() const { return bias_; }
    const shadows::ShadowSampling& shadow_sampling() const { return sampling_; }
    int pcf_radius() const { return pcf_radius_; }

private:
    animation::Model model_;
    int clip_ = -1;
    Bounds bounds_;
    engine::Camera camera_;
    engine::Light light_;
    animation::Animator animator_;
    engine::SkinnedModel skinned_;
    engine::ModelPalettes palettes_;
    struct Caster {
        glm::mat4 model;
        shadows::Aabb box;
        glm::vec4 color;
    };
    void draw_static(const engine::Mesh& mesh, const glm::mat4& model, const glm::mat4& view,
                     const glm::mat4& projection, glm::vec4 color, bool textured);
    void depth_pass();
    void build_lit_programs();  // from the cascade count, pcf_radius_ and show_cascades_ (with shadows only)

    engine::Program ground_program_;
    engine::Mesh ground_;
    engine::Mesh box_;
    engine::Texture ground_texture_;
    glm::mat4 ground_model_{1.0f};
    std::vector<Caster> casters_;
    shadows::Aabb scene_bounds_;  // casters and receivers
    // Shadows (when options.cascades > 0).
    shadows::CascadeSettings shadow_settings_;
    shadows::DepthBias bias_;
    shadows::ShadowSampling sampling_;
    int pcf_radius_ = 0;
    const engine::ShaderLibrary* shaders_;
    engine::Api api_;
    std::unique_ptr<shadows::ShadowMapArray> maps_;
    std::unique_ptr<shadows::ShadowMapView> map_view_;
    shadows::DepthPrograms depth_programs_;
    shadows::ShadowUniforms ground_shadows_, model_shadows_;
    shadows::CascadeSet cascade_set_;
    std::array<CascadeStats, shadows::max_cascades> stats_{};
    std::vector<std::vector<animation::Aabb>> slot_bounds_;  // per mesh (animation::slot_bounds)
    bool show_cascades_ = false;
    float aspect_ = 4.0f / 3.0f;
    std::unique_ptr<engine::SkeletonLines> skeleton_lines_;
    bool model_visible_ = true;
    bool skeleton_visible_ = false;
    bool wireframe_ = false;
    bool gles_ = false;
};

using samples::find_clip;

}  // namespace sinew::viewer
