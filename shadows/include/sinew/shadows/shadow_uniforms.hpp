#pragma once
// Setting shaders/shadow.glsl's uniforms (names listed there) for a CascadeSet and its maps.
#include <sinew/engine/shader.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_map.hpp>

namespace sinew::shadows {

struct ShadowSampling {
    float normal_offset_texels = 1.5f;  // see DepthBias::normal_offset_texels
    int pcf_radius = 1;                 // 0: the hardware 2x2 tap alone; r: (2r+1)^2 taps
};

// World -> shadow texture space ([0,1]^3) for a light view-projection.
glm::mat4 shadow_texture_matrix(const glm::mat4& light_view_proj);

// Uniform locations of shadow.glsl in one program, looked up once.
class ShadowUniforms {
public:
    ShadowUniforms() = default;
    explicit ShadowUniforms(const engine::Program& program);

    // Uses the program, binds the array to texture_unit and sets every shadow.glsl uniform.
    void apply(const CascadeSet& set, const ShadowMapArray& maps, int texture_unit, const ShadowSampling& sampling) const;

private:
    GLuint program_ = 0;
    GLint map_ = -1, matrices_ = -1, splits_ = -1, count_ = -1, blend_ = -1, offsets_ = -1, texel_ = -1, pcf_ = -1,
          light_ = -1, colors_ = -1;
};

// The one-call form: looks the locations up each time.
void set_shadow_uniforms(const engine::Program& program, const CascadeSet& set, const ShadowMapArray& maps,
                         int texture_unit, const ShadowSampling& sampling = {});

// shaders/shadow_single.glsl's uniforms for one directional or spot light's map (uses the
// program, binds the map to texture_unit).
void set_single_shadow_uniforms(const engine::Program& program, const LightMatrices& light, const ShadowMap& map,
                                int texture_unit, const ShadowSampling& sampling = {});

}  // namespace sinew::shadows
