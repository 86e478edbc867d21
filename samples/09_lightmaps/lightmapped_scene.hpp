#pragma once
// The scene of 09_lightmaps: the demo's static ground and boxes (lightmap::demo_scene) lit
// only by their baked lightmap, drawn the handbook's way (base texture, then the map
// multiplied on in a second pass with glBlendFunc(GL_DST_COLOR, GL_ZERO)) or in one pass
// through a second UV set; the demo character walks through it, drawn with the real-time
// cascaded shadows of every caster by renderer::FrameRenderer, whose cascades the baked
// surfaces then read for the character's shadow (shaders/lightmap.frag). Also drawn by the
// benchmarks.
#include <sinew/animation/animator.hpp>
#include <sinew/animation/bounds.hpp>
#include <sinew/animation/model.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/engine/texture.hpp>
#include <sinew/renderer/frame_renderer.hpp>
#include <sinew/lightmap/bake.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>

#include <filesystem>
#include <memory>
#include <vector>

namespace sinew::samples {

struct LightmapSceneOptions {
    enum class Method { one_pass, two_pass } method = Method::one_pass;
    // lit: the sample's picture. unlit: the base colours alone (the benchmarks' baseline).
    // baked_shadow / realtime_shadow: r = the sun's visibility, baked or by the cascades,
    // g = 1 on the ground, the boxes alone casting (the agreement check).
    enum class Show { lit, unlit, baked_shadow, realtime_shadow } show = Show::lit;
    bool rebake = false;             // otherwise cache/lightmap.exr is reused when it matches
    std::filesystem::path cache;     // the folder of lightmap.exr and lightmap.png
    bool character = true;
    int cascades = 4;                // 0: no real-time shadows
    int shadow_size = 2048;
};

class LightmappedScene {
public:
    LightmappedScene(engine::Context& context, const engine::ShaderLibrary& shaders, const LightmapSceneOptions& options);

    void draw(float seconds, int width, int height);  // into the bound framebuffer
    void set_method(LightmapSceneOptions::Method method) { options_.method = method; }
    LightmapSceneOptions::Method method() const { return options_.method; }
    void set_show(LightmapSceneOptions::Show show) { options_.show = show; }

    bool baked() const { return baked_; }  // false: read from the cache
    const lightmap::Lightmap& lightmap() const { return map_; }
    const lightmap::Scene& static_scene() const { return scene_; }
    const engine::Camera& camera() const { return camera_; }
    // Pixel (x right, y down) where a world point lands in a frame of that size.
    glm::vec2 project(glm::vec3 world, int width, int height) const;
    // Where the character stands at a time (its feet), for the checks.
    glm::vec3 character_position(float seconds) const;

private:
    struct StaticDraw {
        engine::Mesh mesh;
        glm::vec4 color;
        bool textured;
        bool ground;
        shadows::Aabb box;
    };
    void draw_static(int pass) const;

    LightmapSceneOptions options_;
    lightmap::Scene scene_;
    lightmap::Lightmap map_;
    bool baked_ = false;
    engine::Camera camera_;
    engine::Program program_;
    std::vector<StaticDraw> draws_;
    engine::Texture ground_texture_, light_texture_, visibility_texture_;
    shadows::Aabb scene_bounds_;
    // The real-time part: the renderer draws the character and fills the cascades (the boxes
    // cast into them); the baked statics are drawn over its shading of them.
    animation::Model character_;
    int walk_ = -1;
    std::unique_ptr<engine::SkinnedModel> skinned_;
    engine::ModelPalettes palettes_;
    std::unique_ptr<animation::Animator> animator_;
    glm::mat4 character_world_{1.0f};
    std::unique_ptr<renderer::FrameRenderer> renderer_;
    std::vector<renderer::StaticMesh> casters_;
    shadows::ShadowUniforms shadow_uniforms_;
    shadows::ShadowSampling sampling_;
};

}  // namespace sinew::samples
