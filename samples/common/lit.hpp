#pragma once
// Setting the uniforms of shaders/lit.vert + lit.frag (the handbook's names).
#include <sinew/engine/shader.hpp>

#include <epoxy/gl.h>
#include <glm/glm.hpp>

namespace sinew::samples {

struct PhongMaterial {
    glm::vec4 color{1.0f};
    float ambient = 0.15f;
    float diffuse = 0.85f;
    float specular = 0.0f;  // 0: Lambert only
    float shininess = 40.0f;
    glm::vec3 emissive{0.0f};
};

inline void set_transforms(const engine::Program& p, const glm::mat4& model, const glm::mat4& view,
                           const glm::mat4& projection) {
    const glm::mat4 model_view = view * model;
    const glm::mat4 normal = glm::transpose(glm::inverse(model_view));
    glUniformMatrix4fv(p.uniform("uModelView"), 1, GL_FALSE, &model_view[0][0]);
    glUniformMatrix4fv(p.uniform("uProjection"), 1, GL_FALSE, &projection[0][0]);
    glUniformMatrix4fv(p.uniform("uNormalMat"), 1, GL_FALSE, &normal[0][0]);
}

inline void set_material(const engine::Program& p, const PhongMaterial& m) {
    glUniform4fv(p.uniform("uColor"), 1, &m.color[0]);
    glUniform3fv(p.uniform("uEmissive"), 1, &m.emissive[0]);
    glUniform1f(p.uniform("uAmbient"), m.ambient);
    glUniform1f(p.uniform("uDiffuse"), m.diffuse);
    glUniform1f(p.uniform("uSpecular"), m.specular);
    glUniform1f(p.uniform("uShininess"), m.shininess);
}

inline void set_light(const engine::Program& p, const glm::vec3& world_position, const glm::mat4& view) {
    const glm::vec3 v = glm::vec3(view * glm::vec4(world_position, 1.0f));
    glUniform3fv(p.uniform("uLightPosViewSpace"), 1, &v[0]);
}

}  // namespace sinew::samples
