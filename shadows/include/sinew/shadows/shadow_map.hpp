#pragma once
// Depth-only shadow maps and the depth pass that fills them.
//
// ShadowMapArray: one GL_TEXTURE_2D_ARRAY (DEPTH_COMPONENT16 or DEPTH_COMPONENT24), a layer per
// cascade, attached with glFramebufferTextureLayer. Cascades are orthographic, so their depth is
// linear and 16 bits split even the farthest demo cascade's box (~80 m deep) into ~1.2 mm steps,
// far below the texel-sized bias. Which is cheaper depends on the lookup
// (cascade_depth_bits_for): 16 bits clear and write half the bytes, which wins for the one-tap
// kernel; 24 bits (stored in 32) are cheaper per tap on llvmpipe, which wins once a pixel reads
// four taps or more (docs/DESIGN.md has the figures). ShadowMap: one GL_TEXTURE_2D
// (DEPTH_COMPONENT24) for a single directional (orthographic) or spot (perspective) light,
// whose non-linear depth needs the bits. Both have no colour attachment, compare mode
// COMPARE_REF_TO_TEXTURE with LEQUAL and linear filtering (hardware 2x2 PCF), clamp to edge;
// the sampling shaders treat positions outside the map as lit (GLES 3.0 has no border colour).
//
// The depth pass draws the caller's casters: render(set, bias, draw) calls draw(layer) once per
// cascade with that layer bound and ready; for each caster the caller asks layer.admit(box),
// and for those admitted binds a depth program (DepthPrograms: shadow_depth.vert with and
// without SINEW_SKINNED), sets uLightViewProj to layer.cascade().light_view_proj
// (DepthUniforms) and draws.
//
// admit() culls (cascade_touches). By default every render clears each layer whole, so
// whatever the callback draws, nothing stale survives into the next frame. With
// set_footprint_clears(true) admit() also records the caster's footprint, the texels its
// light-space box covers, and the next render clears only those (scissored glClear): on
// llvmpipe a full clear of four 2048^2 layers costs more than drawing the demo's casters. That
// mode holds only while nothing is drawn that admit() did not let through (admit_all() marks a
// whole layer); renderer::FrameRenderer turns it on and keeps that promise itself.
#include <sinew/engine/camera.hpp>
#include <sinew/engine/gl.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/shadows/cascades.hpp>

#include <glm/glm.hpp>

#include <array>
#include <span>
#include <vector>

namespace sinew::shadows {

void delete_sampler(std::uint32_t name);  // glDeleteSamplers, for the handle below

// The cascades' camera from an engine camera (perspective) and the frame's aspect ratio.
CascadeCamera cascade_camera(const engine::Camera& camera, float aspect);

// Bias a user can reason about, in shadow-map texels, scaled per cascade by its texel size.
struct DepthBias {
    // glPolygonOffset factor: multiples of the surface's depth change across one texel.
    float slope = 1.5f;
    // Constant offset: this many texels' world size, turned into depth units for each cascade
    // (its depth range differs), so every cascade gets the same bias in world terms per texel.
    float constant_texels = 1.0f;
    // Lit pass: receivers are pushed along their normal by this many texels of their cascade,
    // times the sine of the angle to the light (none when facing it, full at grazing angles).
    float normal_offset_texels = 1.5f;
};

// Bits of the cascade array's depth format for a lookup kernel: 16 for PCF radius 0 (one
// hardware tap a pixel), 24 for radius 1 and up or PCSS (four taps a pixel or more).
int cascade_depth_bits_for(int pcf_radius, bool pcss);
// Bits of the single map's depth format.
inline constexpr int single_map_depth_bits = 24;

// Depth units (for glPolygonOffset's units) that make `world` units of depth in a map whose
// orthographic depth range is depth_range, with a depth buffer of depth_bits (fixed point).
float depth_units_for(float world, float depth_range, int depth_bits);

// The state the depth pass changes (framebuffer, viewport, polygon offset, depth test, mask and
// function, scissor, face culling), saved at begin and restored at end. The pass starts with
// scissor and culling off, culling set to back faces, counter-clockwise front.
struct SavedDepthPassState {
    std::int32_t framebuffer = 0;
    std::int32_t viewport[4] = {0, 0, 0, 0};
    bool polygon_offset = false;
    float offset_factor = 0, offset_units = 0;
    bool depth_test = false;
    bool depth_mask = true;
    std::uint32_t depth_func = 0;
    bool scissor_test = false;
    std::int32_t scissor[4] = {0, 0, 0, 0};
    bool cull_face = false;
    std::uint32_t cull_mode = 0, front_face = 0;
};

// Texels [x0, x1) x [y0, y1) of a shadow map layer.
struct TexelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    long long area() const { return empty() ? 0 : (long long)(x1 - x0) * (y1 - y0); }
};

// The texels of a cascade's map (resolution^2) that a world box's light-space box covers,
// widened by a texel for rasterization, clipped to the map; empty when it misses.
TexelRect cascade_footprint(const Cascade& cascade, int resolution, const Aabb& world_box);

// One cascade's layer while ShadowMapArray::render fills it: attached, what the previous
// render drew there cleared, the viewport, depth state and the cascade's polygon offset set.
class CascadeLayer {
public:
    int index() const { return index_; }
    const Cascade& cascade() const { return cascade_; }
    // Can a caster with this world box shadow what reads the cascade (cascade_touches)? If so
    // its footprint is recorded, for the next render to clear: draw only what this admits.
    bool admit(const Aabb& world_box);
    // The whole layer counts as drawn (for casters without a box).
    void admit_all();

private:
    friend class ShadowMapArray;
    CascadeLayer(int index, const Cascade& cascade, int resolution, std::vector<TexelRect>& drawn)
        : index_(index), cascade_(cascade), resolution_(resolution), drawn_(drawn) {}
    int index_;
    const Cascade& cascade_;
    int resolution_;
    std::vector<TexelRect>& drawn_;
};

class ShadowMapArray {
public:
    ShadowMapArray() = default;
    // depth_bits: 16 or 24 (cascade_depth_bits_for). Throws sinew::Error when the framebuffer is
    // incomplete or a size or the bits are out of range.
    ShadowMapArray(int resolution, int layers, int depth_bits = 16);

    std::uint32_t texture() const { return texture_.get(); }
    std::uint32_t framebuffer() const { return framebuffer_.get(); }
    // A sampler object reading the layers' raw depth (nearest, no compare), made on first use:
    // for PCSS's blocker search beside the compare sampler.
    std::uint32_t depth_sampler() const;
    int resolution() const { return resolution_; }
    int layers() const { return layers_; }
    int depth_bits() const { return depth_bits_; }
    explicit operator bool() const { return bool(texture_); }

    // draw(CascadeLayer&) once per cascade of the set (at most layers()) whose bit is set in
    // layer_mask; the others are left as they are (cached: neither cleared nor drawn).
    template <class Draw>
    void render(const CascadeSet& set, const DepthBias& bias, Draw&& draw, unsigned layer_mask = ~0u) {
        const SavedDepthPassState saved = begin();
        const int n = set.count < layers_ ? set.count : layers_;
        for (int i = 0; i < n; ++i) {
            if (!(layer_mask & (1u << i))) continue;
            CascadeLayer layer = begin_cascade(i, set, bias);
            draw(layer);
        }
        end(saved);
    }

    // Clear only what the last render's admit() calls recorded (see the top of this file).
    void set_footprint_clears(bool on) { footprint_clears_ = on; }
    bool footprint_clears() const { return footprint_clears_; }

    // What the last render drew into a layer, 0 <= layer < layers() (the footprints, merged):
    // what the next render clears there.
    std::span<const TexelRect> drawn(int layer) const { return drawn_[std::size_t(layer)]; }
    // Forget the footprints: the next render clears every layer it draws whole (for when the
    // texture was written some other way).
    void invalidate();

private:
    SavedDepthPassState begin() const;
    // Attaches layer i, clears what the last render drew there, sets the viewport, the depth
    // state and the cascade's polygon offset.
    CascadeLayer begin_cascade(int i, const CascadeSet& set, const DepthBias& bias);
    void end(const SavedDepthPassState& saved) const;

    engine::TextureHandle texture_;
    engine::FramebufferHandle framebuffer_;
    mutable engine::GlHandle<delete_sampler> depth_sampler_;
    int resolution_ = 0, layers_ = 0, depth_bits_ = 16;
    std::array<std::vector<TexelRect>, max_cascades> drawn_;
    bool footprint_clears_ = false;
};

// A single light's matrices: view, projection (orthographic or perspective) and their product.
struct LightMatrices {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::mat4 view_proj{1.0f};
    float depth_range = 1.0f;        // far - near
    float texel_world_size = 0.0f;   // directional: world units per texel
    float texel_per_distance = 0.0f; // spot: world units per texel at unit distance from the light
    glm::vec3 position{0.0f};        // spot: the light's position
    glm::vec3 direction{0, -1, 0};   // normalised, from the light into the scene
    bool perspective = false;
};

// A directional light covering the whole scene box (orthographic, texel-snapped). The direction
// goes through unit_light_direction (zero or not finite: straight down), bounds that are not
// finite count as none, and a resolution outside 16..8192 (no map has one) throws sinew::Error.
LightMatrices directional_light(glm::vec3 direction, const Aabb& scene_bounds, int resolution);
// A spot light: position, direction (through unit_light_direction), full cone angle in
// degrees, near and far distances.
LightMatrices spot_light(glm::vec3 position, glm::vec3 direction, float cone_degrees, float near_plane,
                         float far_plane, int resolution);

class ShadowMap {
public:
    ShadowMap() = default;
    explicit ShadowMap(int resolution);  // throws sinew::Error when incomplete

    std::uint32_t texture() const { return texture_.get(); }
    int resolution() const { return resolution_; }
    explicit operator bool() const { return bool(texture_); }

    template <class Draw>
    void render(const LightMatrices& light, const DepthBias& bias, Draw&& draw) const {
        const SavedDepthPassState saved = begin(light, bias);
        draw(light);
        end(saved);
    }
    SavedDepthPassState begin(const LightMatrices& light, const DepthBias& bias) const;
    void end(const SavedDepthPassState& saved) const;

private:
    engine::TextureHandle texture_;
    engine::FramebufferHandle framebuffer_;
    int resolution_ = 0;
};

// shadow_depth.vert + shadow_depth.frag, without and with SINEW_SKINNED (skinning.glsl:
// aJoints/aWeights at locations 3/4, uPalette). Uniforms: uLightViewProj, uModel.
struct DepthPrograms {
    engine::Program static_mesh;
    engine::Program skinned_mesh;
};
DepthPrograms build_depth_programs(const engine::ShaderLibrary& library, engine::Api api);

// A depth program's uLightViewProj and uModel, looked up once.
class DepthUniforms {
public:
    DepthUniforms() = default;
    explicit DepthUniforms(const engine::Program& program);
    // Uses the program and sets both.
    void set(const glm::mat4& light_view_proj, const glm::mat4& model) const;

private:
    std::uint32_t program_ = 0;
    std::int32_t light_view_proj_ = -1, model_ = -1;
};

}  // namespace sinew::shadows
