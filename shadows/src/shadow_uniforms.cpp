#include <sinew/animation/error.hpp>
#include <sinew/shadows/cascade_colors.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>

#include <epoxy/gl.h>

#include <array>
#include <cmath>
#include <limits>

namespace sinew::shadows {

glm::mat4 shadow_texture_matrix(const glm::mat4& light_view_proj) {
    glm::mat4 bias(0.5f);
    bias[3] = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    return bias * light_view_proj;
}

std::string shadow_defines(int pcf_radius, int cascades) {
    if (pcf_radius < 0 || pcf_radius > max_pcf_radius)
        throw Error("shadows: PCF radius " + std::to_string(pcf_radius) + " is outside 0.." +
                    std::to_string(max_pcf_radius));
    if (cascades < 1 || cascades > max_cascades)
        throw Error("shadows: " + std::to_string(cascades) + " cascades is outside 1.." + std::to_string(max_cascades));
    return "#define SINEW_SHADOWS 1\n#define SINEW_SHADOW_PCF_RADIUS " + std::to_string(pcf_radius) +
           "\n#define SINEW_SHADOW_CASCADES " + std::to_string(cascades) + "\n";
}

CascadeTextureTransform cascade_texture_transform(const CascadeSet& set, int cascade) {
    // texture = T * light_view_proj * world and light_view = translation * light_space, so
    // T * light_view_proj * inverse(light_space) is diagonal plus a translation.
    const glm::mat4 m = shadow_texture_matrix(set.cascades[std::size_t(cascade)].light_view_proj) *
                        glm::transpose(set.light_space);
    return {{m[0][0], m[1][1], m[2][2]}, glm::vec3(m[3])};
}

ShadowUniforms::ShadowUniforms(const engine::Program& p)
    : program_(p.id()),
      map_(p.uniform("uShadowMap")),
      light_space_(p.uniform("uShadowLightSpace")),
      scales_(p.uniform("uShadowScales")),
      offsets_(p.uniform("uShadowOffsets")),
      range_(p.uniform("uShadowDepthRange")),
      blend_starts_(p.uniform("uShadowBlendStarts")),
      blend_widths_(p.uniform("uShadowBlendWidths")),
      normal_offsets_(p.uniform("uShadowNormalOffsets")),
      texel_(p.uniform("uShadowTexelSize")),
      light_(p.uniform("uShadowLightDirection")),
      colors_(p.uniform("uShadowCascadeColors")),
      depth_map_(p.uniform("uShadowDepth")),
      light_size_(p.uniform("uShadowLightSize")),
      pcss_(p.uniform("uShadowPcss")) {}

void ShadowUniforms::apply(const CascadeSet& set, const ShadowMapArray& maps, int texture_unit,
                           const ShadowSampling& sampling) const {
    glUseProgram(program_);
    glActiveTexture(GLenum(GL_TEXTURE0 + texture_unit));
    glBindTexture(GL_TEXTURE_2D_ARRAY, maps.texture());
    // The array's own compare sampling, whatever sampler object is on the unit (PCSS's depth
    // sampler, when an earlier apply() took the unit below).
    glBindSampler(GLuint(texture_unit), 0);
    glActiveTexture(GL_TEXTURE0);
    std::array<glm::vec3, max_cascades> scales{}, offsets{};
    std::array<float, max_cascades> normal_offsets{};
    const int count = set.count < maps.layers() ? set.count : maps.layers();
    // Pixels move into cascade i (i >= 1) across the band that ends at splits[i]; past the last
    // cascade the bands are out of reach.
    std::array<float, max_cascades> blend_starts, blend_widths{};
    blend_starts.fill(std::numeric_limits<float>::max());
    for (int i = 1; i < count; ++i) {
        const float split = set.splits[std::size_t(i)];
        blend_widths[std::size_t(i)] = set.blend_band * (split - set.splits[std::size_t(i) - 1]);
        blend_starts[std::size_t(i)] = split - blend_widths[std::size_t(i)];
    }
    const glm::vec2 range = count > 0 ? glm::vec2(set.splits[0], set.splits[std::size_t(count)]) : glm::vec2(0.0f);
    for (int i = 0; i < max_cascades; ++i) {
        const CascadeTextureTransform t = cascade_texture_transform(set, i);
        scales[std::size_t(i)] = t.scale;
        offsets[std::size_t(i)] = t.offset;
        normal_offsets[std::size_t(i)] = sampling.normal_offset_texels * set.cascades[std::size_t(i)].texel_world_size;
    }
    glUniform1i(map_, texture_unit);
    glUniformMatrix4fv(light_space_, 1, GL_FALSE, &set.light_space[0][0]);
    glUniform3fv(scales_, max_cascades, &scales[0][0]);
    glUniform3fv(offsets_, max_cascades, &offsets[0][0]);
    glUniform2fv(range_, 1, &range[0]);
    glUniform1fv(blend_starts_, max_cascades, blend_starts.data());
    glUniform1fv(blend_widths_, max_cascades, blend_widths.data());
    glUniform1fv(normal_offsets_, max_cascades, normal_offsets.data());
    glUniform1f(texel_, maps.resolution() > 0 ? 1.0f / float(maps.resolution()) : 0.0f);
    glUniform3fv(light_, 1, &set.light_direction[0]);
    glUniform3fv(colors_, max_cascades, &cascade_colors[0][0]);
    if (depth_map_ >= 0) {
        glActiveTexture(GLenum(GL_TEXTURE0 + texture_unit + 1));
        glBindTexture(GL_TEXTURE_2D_ARRAY, maps.texture());
        glBindSampler(GLuint(texture_unit + 1), maps.depth_sampler());
        glActiveTexture(GL_TEXTURE0);
        std::array<glm::vec2, max_cascades> pcss{};
        for (int i = 0; i < max_cascades; ++i) {
            const glm::vec3 s = scales[std::size_t(i)];
            // Map depth grows away from the light while light-space z falls: the scale is negative.
            pcss[std::size_t(i)] = glm::vec2(std::abs(s.x), s.z != 0.0f ? 1.0f / std::abs(s.z) : 0.0f);
        }
        glUniform1i(depth_map_, texture_unit + 1);
        glUniform1f(light_size_, sampling.pcss_light_size);
        glUniform2fv(pcss_, max_cascades, &pcss[0][0]);
    }
}

SingleShadowUniforms::SingleShadowUniforms(const engine::Program& p)
    : program_(p.id()),
      map_(p.uniform("uShadowMapSingle")),
      matrix_(p.uniform("uShadowMatrixSingle")),
      normal_offset_(p.uniform("uShadowSingleNormalOffset")),
      texel_(p.uniform("uShadowSingleTexelSize")),
      perspective_(p.uniform("uShadowSinglePerspective")),
      position_(p.uniform("uShadowSingleLightPosition")),
      direction_(p.uniform("uShadowSingleLightDirection")) {}

void SingleShadowUniforms::apply(const LightMatrices& light, const ShadowMap& map, int texture_unit,
                                 const ShadowSampling& sampling) const {
    glUseProgram(program_);
    glActiveTexture(GLenum(GL_TEXTURE0 + texture_unit));
    glBindTexture(GL_TEXTURE_2D, map.texture());
    glBindSampler(GLuint(texture_unit), 0);  // the map's own compare sampling, as above
    glActiveTexture(GL_TEXTURE0);
    const glm::mat4 matrix = shadow_texture_matrix(light.view_proj);
    // Directional: a constant offset; spot: texels grow with the distance from the light.
    const glm::vec2 offset = light.perspective ? glm::vec2(0.0f, sampling.normal_offset_texels * light.texel_per_distance)
                                               : glm::vec2(sampling.normal_offset_texels * light.texel_world_size, 0.0f);
    glUniform1i(map_, texture_unit);
    glUniformMatrix4fv(matrix_, 1, GL_FALSE, &matrix[0][0]);
    glUniform2fv(normal_offset_, 1, &offset[0]);
    glUniform1f(texel_, map.resolution() > 0 ? 1.0f / float(map.resolution()) : 0.0f);
    glUniform1i(perspective_, light.perspective ? 1 : 0);
    glUniform3fv(position_, 1, &light.position[0]);
    glUniform3fv(direction_, 1, &light.direction[0]);
}

}  // namespace sinew::shadows
