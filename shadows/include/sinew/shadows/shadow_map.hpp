#pragma once
// Depth-only shadow maps and the depth pass that fills them.
//
// ShadowMapArray: one GL_TEXTURE_2D_ARRAY (DEPTH_COMPONENT24), a layer per cascade, attached
// with glFramebufferTextureLayer. ShadowMap: one GL_TEXTURE_2D for a single directional
// (orthographic) or spot (perspective) light. Both have no colour attachment, compare mode
// COMPARE_REF_TO_TEXTURE with LEQUAL and linear filtering (hardware 2x2 PCF), clamp to edge;
// the sampling shaders treat positions outside the map as lit (GLES 3.0 has no border colour).
//
// The depth pass draws the caller's casters: render(set, bias, draw) calls draw(i, cascade)
// once per cascade with that layer bound and cleared; the caller binds a depth program
// (DepthPrograms: shadow_depth.vert with and without SINEW_SKINNED), sets uLightViewProj to
// cascade.light_view_proj (set_depth_uniforms) and draws what cascade_touches() lets through.
#include <sinew/engine/gl.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/shadows/cascades.hpp>

#include <glm/glm.hpp>

namespace sinew::shadows {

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

// Depth units (for glPolygonOffset's units) that make `world` units of depth in a map whose
// orthographic depth range is depth_range, with a 24-bit depth buffer.
float depth_units_for(float world, float depth_range);

// The state the depth pass changes (framebuffer, viewport, polygon offset, depth test, mask and
// function), saved at begin and restored at end.
struct SavedDepthPassState {
    GLint framebuffer = 0;
    GLint viewport[4] = {0, 0, 0, 0};
    GLboolean polygon_offset = GL_FALSE;
    GLfloat offset_factor = 0, offset_units = 0;
    GLboolean depth_test = GL_FALSE;
    GLboolean depth_mask = GL_TRUE;
    GLint depth_func = GL_LESS;
};

class ShadowMapArray {
public:
    ShadowMapArray() = default;
    // Throws sinew::Error when the framebuffer is incomplete or the sizes are out of range.
    ShadowMapArray(int resolution, int layers);

    GLuint texture() const { return texture_.get(); }
    GLuint framebuffer() const { return framebuffer_.get(); }
    int resolution() const { return resolution_; }
    int layers() const { return layers_; }
    explicit operator bool() const { return bool(texture_); }

    SavedDepthPassState begin() const;
    // Attaches layer i, sets the viewport, clears depth and sets the cascade's polygon offset.
    void begin_cascade(int i, const CascadeSet& set, const DepthBias& bias) const;
    void end(const SavedDepthPassState& saved) const;

    // draw(int cascade, const Cascade&) once per cascade of the set (at most layers()).
    template <class Draw>
    void render(const CascadeSet& set, const DepthBias& bias, Draw&& draw) const {
        const SavedDepthPassState saved = begin();
        const int n = set.count < layers_ ? set.count : layers_;
        for (int i = 0; i < n; ++i) {
            begin_cascade(i, set, bias);
            draw(i, set.cascades[std::size_t(i)]);
        }
        end(saved);
    }

private:
    engine::TextureHandle texture_;
    engine::FramebufferHandle framebuffer_;
    int resolution_ = 0, layers_ = 0;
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

// A directional light covering the whole scene box (orthographic, texel-snapped).
LightMatrices directional_light(glm::vec3 direction, const Aabb& scene_bounds, int resolution);
// A spot light: position, direction, full cone angle in degrees, near and far distances.
LightMatrices spot_light(glm::vec3 position, glm::vec3 direction, float cone_degrees, float near_plane,
                         float far_plane, int resolution);

class ShadowMap {
public:
    ShadowMap() = default;
    explicit ShadowMap(int resolution);  // throws sinew::Error when incomplete

    GLuint texture() const { return texture_.get(); }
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

// Uses the program and sets uLightViewProj and uModel.
void set_depth_uniforms(const engine::Program& program, const glm::mat4& light_view_proj, const glm::mat4& model);

}  // namespace sinew::shadows
