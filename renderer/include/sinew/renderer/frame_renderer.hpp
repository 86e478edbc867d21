#pragma once
// The frame a game draws: skinned characters and static meshes under one light, with cascaded
// shadows. The game gives the camera, the light, the shadow settings and this frame's draw list;
// the renderer culls every caster per cascade, fills the shadow layers (skinned and static
// casters, back faces culled for closed meshes, only what the last frame drew cleared), then
// draws the lit pass with the shadow lookups (closed static meshes' back faces culled again;
// a receiver no caster's shadow can reach drawn without them) and the optional views (cascade
// tint, skeleton overlay, the shadow-map layers as an image).
//
//   renderer::FrameRenderer frame(*context, shaders, {.cascades = 4});
//   ...every frame, into the bound framebuffer:
//   const renderer::Character hero{&gpu_model, &palettes, world};
//   const renderer::StaticMesh ground{&plane, {.color = {0.8f, 0.8f, 0.8f, 1}}, glm::mat4(1), box};
//   frame.render({camera, light, width, height, {&hero, 1}, {&ground, 1}});
//
// Programs are compiled once per variant (defines) and their uniform locations looked up once;
// render() sets them through typed setters and allocates nothing once every variant it needs
// has been met (the first frames). Errors at creation throw sinew::Error; render() throws one
// only for a draw list it cannot draw (a draw without its mesh, model or palettes, palettes
// made for another model or method), checked before anything is drawn.
//
// Games with their own shaders keep the lower path: include shadow_vertex.glsl / shadow.glsl
// with shadows::shadow_defines(), and bind the last frame's cascades to their program with
// shadows::ShadowUniforms(program).apply(frame.cascades(), *frame.shadow_maps(), unit, sampling).
#include <sinew/animation/bounds.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/engine/texture.hpp>
#include <sinew/raster/image.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_map.hpp>
#include <sinew/shadows/shadow_map_view.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace sinew::renderer {

// The handbook's Phong terms (phong.glsl): ambient + diffuse * N.L + specular * (R.V)^shininess.
struct Phong {
    float ambient = 0.25f;
    float diffuse = 0.8f;
    float specular = 0.0f;
    float shininess = 40.0f;
};

// A static mesh's surface: color times the texture (when given) at the mesh's UVs, lit by Phong.
struct Material {
    glm::vec4 color{1.0f};
    const engine::Texture* texture = nullptr;  // the game keeps it alive while it is drawn
    Phong phong{};
    glm::vec3 emissive{0.0f};
};

// One draw of a static mesh (position, normal, UV at the standard locations: engine::upload).
struct StaticMesh {
    const engine::Mesh* mesh = nullptr;
    Material material{};
    glm::mat4 world{1.0f};
    // World-space box of the mesh as placed: culls it per cascade, bounds the texels its
    // shadow covers and, for a receiver, decides whether any shadow can reach it (render()),
    // so it must hold the whole mesh. An empty box (the default) makes a caster count as
    // covering every layer and reaching every receiver, and keeps a receiver's lookups.
    animation::Aabb bounds{};
    bool casts = true;
    bool receives = true;
    // Encloses a volume with counter-clockwise front faces: its depth and lit draws cull back
    // faces (the nearest surface seen from the light or from a camera outside it is always a
    // front face), halving the raster work. A camera inside it sees through it.
    bool closed = false;
    // False: it casts (when casts) but the lit pass leaves it out, for what the game shades
    // itself after render() (a lightmapped scene, say) with the same cascades.
    bool visible = true;
};

// One draw of a skinned character: its GPU model, this frame's palettes (engine::compute_palettes)
// and where it stands. Its box for culling comes from the palettes each frame.
struct Character {
    const engine::SkinnedModel* model = nullptr;
    const engine::ModelPalettes* palettes = nullptr;
    glm::mat4 world{1.0f};
    bool casts = true;
    bool receives = true;
    Phong phong{0.25f, 0.8f, 0.25f, 40.0f};
    // Model-space joint matrices (the animator's models()) for the skeleton overlay; empty: none.
    std::span<const glm::mat4> joint_models{};
};

struct Light {
    glm::vec3 position{4.0f, 8.0f, 6.0f};  // world: the lit pass's point light (far away: the sun)
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // world, from the light into the scene: the shadows'
};

struct ShadowSettings {
    int cascades = 4;  // 0: no shadows, 1..shadows::max_cascades
    float lambda = 0.75f;
    int resolution = 2048;
    bool stable = true;
    float blend_band = 0.1f;
    shadows::DepthBias bias{};  // slope, constant and normal offset, in texels
    int pcf_radius = 0;         // 0..shadows::max_pcf_radius, compiled into the lit programs
    // Cached far cascades: 1 renders every cascade every frame. N > 1 keeps cascades 1.. from
    // the frame they were drawn, up to N frames, and draws one again sooner only when a caster
    // in it moved (its box changed, or it came or went), the light turned, or the camera moved
    // its slice out of the kept map. Those cascades are fitted cache_margin larger (so the kept
    // light-space matrix holds the slice while the camera moves a little) and cull casters by
    // receivers widened by the same margin (a kept map must hold what the moved slice needs).
    // The near cascade is drawn every frame. Must be >= 1.
    int cache_interval = 1;
    // Contact-hardening soft shadows (PCSS, shadow.glsl's SINEW_SHADOW_PCSS) instead of the PCF
    // kernel when > 0: the light's size, penumbra width per unit of distance from blocker to
    // receiver (the sun is about 0.01). 0: off. Must be finite and not negative.
    float pcss_light_size = 0.0f;
    float cache_margin = 0.05f;  // of each far cascade's sphere radius, 0..1
    // Empty when usable, else one line saying what is wrong.
    std::string validate() const;
    shadows::CascadeSettings cascade_settings() const;
};

struct View {
    bool cascade_tint = false;  // each pixel tinted by the cascade it reads (with shadows)
    // Each pixel tinted by the shadow texels per screen pixel where it reads its cascade
    // (shadows::texel_density_color; with shadows): over- and under-sampled regions.
    bool texel_density = false;
    bool skeleton = false;      // joints as lines over the frame (characters with joint_models)
    bool wireframe = false;     // characters as lines (desktop GL only: GLES has no polygon mode)
    glm::vec4 clear_color{0.55f, 0.65f, 0.78f, 1.0f};
};

struct Frame {
    engine::Camera camera{};
    Light light{};
    int width = 1, height = 1;  // the bound framebuffer's size: the aspect ratio
    std::span<const Character> characters{};
    std::span<const StaticMesh> meshes{};
    // World box of everything that casts or receives: the cascades reach toward the light to
    // hold every caster and cut their slices to it. Empty: this frame's draws' boxes.
    animation::Aabb scene_bounds{};
};

struct CascadeStats {
    int draws = 0;
    std::size_t triangles = 0;
    bool rendered = false;  // drawn this frame (false: kept from an earlier one)
    int age = 0;            // frames since it was drawn
};

class FrameRenderer {
public:
    // Throws sinew::Error when the settings are invalid, a program does not build or the shadow
    // maps cannot be made.
    FrameRenderer(engine::Context& context, const engine::ShaderLibrary& shaders, const ShadowSettings& shadows = {},
                  const View& view = {});
    ~FrameRenderer();
    FrameRenderer(const FrameRenderer&) = delete;
    FrameRenderer& operator=(const FrameRenderer&) = delete;

    // New settings: maps reallocated when the count, the resolution or their depth bits change
    // (shadows::cascade_depth_bits_for the kernel), lit programs rebuilt when the count or the
    // kernel does. Throws sinew::Error when invalid (nothing changes).
    void configure(const ShadowSettings& shadows);
    void set_view(const View& view);  // a new cascade tint rebuilds the lit programs
    const ShadowSettings& shadow_settings() const { return settings_; }
    const View& view() const { return view_; }

    // Depth passes into the cascades, then clear and the lit pass into the bound framebuffer.
    // The GL state it touches (depth test, culling, polygon mode, blending off) is its own: it
    // leaves depth test on and culling off, as most games draw next.
    // A receiver that no caster's shadow can reach is drawn without the shadow lookups: its
    // box, widened by what a lookup reads beside its pixel (bilinear tap, kernel, normal
    // offset, in the largest cascade texel), meets no caster's box swept away from the light.
    // Visibility would be exactly 1 there, so the pixels are the same. A ground in tiles lets
    // the tiles outside every shadow skip the lookups; an empty box (a receiver's or a
    // caster's) counts as reaching everything. The cascade tint and texel density views keep
    // every lookup.
    void render(const Frame& frame);

    // Of the last render.
    bool has_shadows() const { return maps_ != nullptr; }
    const shadows::CascadeSet& cascades() const { return set_; }
    const shadows::ShadowMapArray* shadow_maps() const { return maps_.get(); }
    std::span<const CascadeStats> cascade_stats() const { return {stats_.data(), std::size_t(set_.count)}; }
    // Receivers (characters and static meshes) whose lit draw skipped the shadow lookups: no
    // caster's shadow can reach their box (see render()).
    int unshadowed_receivers() const { return unshadowed_receivers_; }
    // The depth layers side by side, cell_size pixels each (--show shadowmaps). Throws without
    // shadows.
    raster::Image shadow_maps_image(int cell_size) const;
    // How many programs it has compiled so far (each variant once).
    int programs_built() const { return programs_built_; }

private:
    struct Lit;
    struct Depth;
    // `skinning`: the model's SkinnedModel::skinning_defines(), empty for static meshes.
    Lit& lit_program(const std::string& skinning, bool shadowed);
    Depth& depth_program(const std::string& skinning);
    void depth_pass(const Frame& frame, unsigned layers);
    void lit_pass(const Frame& frame);
    void draw_skeletons(const Frame& frame, const glm::mat4& view_projection);
    std::string lit_defines(bool shadowed) const;

    engine::Context* context_;
    const engine::ShaderLibrary* shaders_;
    ShadowSettings settings_;
    View view_;
    std::unique_ptr<shadows::ShadowMapArray> maps_;
    mutable std::unique_ptr<shadows::ShadowMapView> map_view_;
    std::vector<std::unique_ptr<Lit>> lit_;
    std::vector<std::unique_ptr<Depth>> depth_;
    shadows::CascadeSet set_{};
    std::array<CascadeStats, shadows::max_cascades> stats_{};
    // Cached cascades (cache_interval > 1): what each layer was drawn with, and the boxes of
    // the casters that touched it then (a change in them draws it again).
    unsigned choose_layers(const Frame& frame);
    std::array<shadows::Cascade, shadows::max_cascades> kept_{};
    std::array<bool, shadows::max_cascades> kept_valid_{};
    std::array<std::vector<animation::Aabb>, shadows::max_cascades> kept_casters_;
    std::vector<animation::Aabb> casters_now_;
    glm::mat4 kept_light_space_{0.0f};
    std::vector<animation::Aabb> character_boxes_;  // this frame's, per character
    // Receiver culling: this frame's casters' world boxes, whether one has no box (it may
    // shadow anything), and how far beside a receiver a lookup reads (world units).
    bool may_be_shadowed(const animation::Aabb& receiver) const;
    std::vector<animation::Aabb> caster_boxes_;
    bool unbounded_caster_ = false;
    float lookup_reach_ = 0.0f;
    int unshadowed_receivers_ = 0;
    // The skeleton overlay's lines.
    engine::Program line_program_;
    std::int32_t line_view_projection_ = -1, line_color_ = -1;
    engine::VertexArrayHandle line_vao_;
    engine::BufferHandle line_buffer_;
    std::size_t line_capacity_ = 0;
    std::vector<glm::vec3> line_points_;
    int programs_built_ = 0;
};

}  // namespace sinew::renderer
