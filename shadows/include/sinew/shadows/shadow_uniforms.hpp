#pragma once
// Setting shaders/shadow.glsl's uniforms (names listed there) for a CascadeSet and its maps.
#include <sinew/engine/shader.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_map.hpp>

#include <string>

namespace sinew::shadows {

struct ShadowSampling {
    // See DepthBias::normal_offset_texels; up to 10, which culling's margin covers
    // (receiver_margin_texels).
    float normal_offset_texels = 1.5f;
    // With SINEW_SHADOW_PCSS (shadow.glsl): the light's size, penumbra width per unit of
    // distance from blocker to receiver (world units per world unit).
    float pcss_light_size = 0.0f;
};

inline constexpr int max_pcf_radius = 5;

// The defines a lit program needs before its sources to include shadow.glsl (or
// shadow_single.glsl): SINEW_SHADOWS, the PCF kernel and the cascade count, both compiled in.
// Radius 0 (the default) is the hardware 2x2 tap alone, 1 a 3x3-texel tent from four such taps
// at half-texel offsets, r >= 2 is (2r+1)^2 of them, 0..5 (the
// culling margin, receiver_margin_texels, covers up to 5). cascades, 1..max_cascades, is the
// most the program reads: build it for the set's count (each costs the vertex stage a
// coordinate and the fragment stage a compare). Throws sinew::Error outside those ranges.
std::string shadow_defines(int pcf_radius = 0, int cascades = max_cascades);

// World -> shadow texture space ([0,1]^3) for a light view-projection.
glm::mat4 shadow_texture_matrix(const glm::mat4& light_view_proj);

// Cascade i's shadow texture space from the set's light space (CascadeSet::light_space), a
// per-axis scale and offset: texture = light_space_position * scale + offset. Exact, since every
// cascade shares the light rotation and projects orthographically; shadow.glsl relies on it.
struct CascadeTextureTransform {
    glm::vec3 scale{1.0f};
    glm::vec3 offset{0.0f};
};
CascadeTextureTransform cascade_texture_transform(const CascadeSet& set, int cascade);

// Uniform locations of shadow.glsl in one program, looked up once.
class ShadowUniforms {
public:
    ShadowUniforms() = default;
    explicit ShadowUniforms(const engine::Program& program);

    // Uses the program, binds the array to texture_unit and sets every shadow.glsl uniform;
    // with SINEW_SHADOW_PCSS also binds the array to texture_unit + 1 with the maps' raw-depth
    // sampler object (left bound there).
    void apply(const CascadeSet& set, const ShadowMapArray& maps, int texture_unit, const ShadowSampling& sampling) const;

private:
    std::uint32_t program_ = 0;
    std::int32_t map_ = -1, light_space_ = -1, scales_ = -1, offsets_ = -1, range_ = -1, blend_starts_ = -1, blend_widths_ = -1, normal_offsets_ = -1, texel_ = -1,
          light_ = -1, colors_ = -1, depth_map_ = -1, light_size_ = -1, pcss_ = -1;
};

// shaders/shadow_single.glsl's uniforms in one program, looked up once, for one directional or
// spot light's map.
class SingleShadowUniforms {
public:
    SingleShadowUniforms() = default;
    explicit SingleShadowUniforms(const engine::Program& program);

    // Uses the program, binds the map to texture_unit and sets every shadow_single.glsl uniform.
    void apply(const LightMatrices& light, const ShadowMap& map, int texture_unit, const ShadowSampling& sampling = {}) const;

private:
    std::uint32_t program_ = 0;
    std::int32_t map_ = -1, matrix_ = -1, normal_offset_ = -1, texel_ = -1, perspective_ = -1, position_ = -1,
                 direction_ = -1;
};

}  // namespace sinew::shadows
