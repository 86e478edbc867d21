#include <sinew/shadows/cascade_colors.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>

#include <array>

namespace sinew::shadows {

glm::mat4 shadow_texture_matrix(const glm::mat4& light_view_proj) {
    glm::mat4 bias(0.5f);
    bias[3] = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    return bias * light_view_proj;
}

ShadowUniforms::ShadowUniforms(const engine::Program& p)
    : program_(p.id()),
      map_(p.uniform("uShadowMap")),
      matrices_(p.uniform("uShadowMatrices")),
      splits_(p.uniform("uShadowSplits")),
      count_(p.uniform("uShadowCascadeCount")),
      blend_(p.uniform("uShadowBlendBand")),
      offsets_(p.uniform("uShadowNormalOffsets")),
      texel_(p.uniform("uShadowTexelSize")),
      pcf_(p.uniform("uShadowPcfRadius")),
      light_(p.uniform("uShadowLightDirection")),
      colors_(p.uniform("uShadowCascadeColors")) {}

void ShadowUniforms::apply(const CascadeSet& set, const ShadowMapArray& maps, int texture_unit,
                           const ShadowSampling& sampling) const {
    glUseProgram(program_);
    glActiveTexture(GLenum(GL_TEXTURE0 + texture_unit));
    glBindTexture(GL_TEXTURE_2D_ARRAY, maps.texture());
    glActiveTexture(GL_TEXTURE0);
    std::array<glm::mat4, max_cascades> matrices;
    std::array<float, max_cascades> offsets{};
    for (int i = 0; i < max_cascades; ++i) {
        const Cascade& c = set.cascades[std::size_t(i)];
        matrices[std::size_t(i)] = shadow_texture_matrix(c.light_view_proj);
        offsets[std::size_t(i)] = sampling.normal_offset_texels * c.texel_world_size;
    }
    const int count = set.count < maps.layers() ? set.count : maps.layers();
    glUniform1i(map_, texture_unit);
    glUniformMatrix4fv(matrices_, max_cascades, GL_FALSE, &matrices[0][0][0]);
    glUniform1fv(splits_, max_cascades + 1, set.splits.data());
    glUniform1i(count_, count);
    glUniform1f(blend_, set.blend_band);
    glUniform1fv(offsets_, max_cascades, offsets.data());
    glUniform1f(texel_, maps.resolution() > 0 ? 1.0f / float(maps.resolution()) : 0.0f);
    glUniform1i(pcf_, sampling.pcf_radius);
    glUniform3fv(light_, 1, &set.light_direction[0]);
    glUniform3fv(colors_, max_cascades, &cascade_colors[0][0]);
}

void set_shadow_uniforms(const engine::Program& program, const CascadeSet& set, const ShadowMapArray& maps,
                         int texture_unit, const ShadowSampling& sampling) {
    ShadowUniforms(program).apply(set, maps, texture_unit, sampling);
}

void set_single_shadow_uniforms(const engine::Program& p, const LightMatrices& light, const ShadowMap& map,
                                int texture_unit, const ShadowSampling& sampling) {
    p.use();
    glActiveTexture(GLenum(GL_TEXTURE0 + texture_unit));
    glBindTexture(GL_TEXTURE_2D, map.texture());
    glActiveTexture(GL_TEXTURE0);
    const glm::mat4 matrix = shadow_texture_matrix(light.view_proj);
    // Directional: a constant offset; spot: texels grow with the distance from the light.
    const glm::vec2 offset = light.perspective ? glm::vec2(0.0f, sampling.normal_offset_texels * light.texel_per_distance)
                                               : glm::vec2(sampling.normal_offset_texels * light.texel_world_size, 0.0f);
    glUniform1i(p.uniform("uShadowMapSingle"), texture_unit);
    glUniformMatrix4fv(p.uniform("uShadowMatrixSingle"), 1, GL_FALSE, &matrix[0][0]);
    glUniform2fv(p.uniform("uShadowSingleNormalOffset"), 1, &offset[0]);
    glUniform1f(p.uniform("uShadowSingleTexelSize"), map.resolution() > 0 ? 1.0f / float(map.resolution()) : 0.0f);
    glUniform1i(p.uniform("uShadowSinglePcfRadius"), sampling.pcf_radius);
    glUniform1i(p.uniform("uShadowSinglePerspective"), light.perspective ? 1 : 0);
    glUniform3fv(p.uniform("uShadowSingleLightPosition"), 1, &light.position[0]);
    glUniform3fv(p.uniform("uShadowSingleLightDirection"), 1, &light.direction[0]);
}

}  // namespace sinew::shadows
