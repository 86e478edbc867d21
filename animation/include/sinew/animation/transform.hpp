#pragma once
// A joint's local transform as translation, rotation, scale; its matrix is T * R * S.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace sinew::animation {

struct Transform {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // glm order: w, x, y, z
    glm::vec3 scale{1.0f};

    static Transform identity() { return {}; }
};

// T * R * S as an affine mat4 (last row 0, 0, 0, 1).
glm::mat4 to_matrix(const Transform& transform);

// Splits an affine matrix into T, R, S. Shear is lost; a negative determinant goes into scale.x.
Transform decompose(const glm::mat4& matrix);

}  // namespace sinew::animation
