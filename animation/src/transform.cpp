#include <sinew/animation/transform.hpp>

namespace sinew::animation {

glm::mat4 to_matrix(const Transform& t) {
    glm::mat3 r = glm::mat3_cast(t.rotation);
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(r[0] * t.scale.x, 0.0f);
    m[1] = glm::vec4(r[1] * t.scale.y, 0.0f);
    m[2] = glm::vec4(r[2] * t.scale.z, 0.0f);
    m[3] = glm::vec4(t.translation, 1.0f);
    return m;
}

Transform decompose(const glm::mat4& m) {
    Transform t;
    t.translation = glm::vec3(m[3]);
    glm::vec3 c0(m[0]), c1(m[1]), c2(m[2]);
    t.scale = glm::vec3(glm::length(c0), glm::length(c1), glm::length(c2));
    if (glm::dot(c0, glm::cross(c1, c2)) < 0.0f) t.scale.x = -t.scale.x;
    glm::mat3 r;
    r[0] = t.scale.x != 0.0f ? c0 / t.scale.x : glm::vec3(1, 0, 0);
    r[1] = t.scale.y != 0.0f ? c1 / t.scale.y : glm::vec3(0, 1, 0);
    r[2] = t.scale.z != 0.0f ? c2 / t.scale.z : glm::vec3(0, 0, 1);
    t.rotation = glm::normalize(glm::quat_cast(r));
    return t;
}

}  // namespace sinew::animation
