#pragma once
// Affine helpers shared by the jobs (private to the library).
#include <sinew/animation/transform.hpp>

namespace sinew::animation::detail {

// T * R * S without building three matrices.
inline glm::mat4 compose(const Transform& t) {
    const glm::quat& q = t.rotation;
    float xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    float xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    float wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    glm::mat4 m;
    m[0] = glm::vec4(1.0f - 2.0f * (yy + zz), 2.0f * (xy + wz), 2.0f * (xz - wy), 0.0f) * t.scale.x;
    m[1] = glm::vec4(2.0f * (xy - wz), 1.0f - 2.0f * (xx + zz), 2.0f * (yz + wx), 0.0f) * t.scale.y;
    m[2] = glm::vec4(2.0f * (xz + wy), 2.0f * (yz - wx), 1.0f - 2.0f * (xx + yy), 0.0f) * t.scale.z;
    m[3] = glm::vec4(t.translation, 1.0f);
    return m;
}

// a * b for affine matrices (both with last row 0 0 0 1): 12 of the 16 column products.
inline glm::mat4 affine_multiply(const glm::mat4& a, const glm::mat4& b) {
    glm::mat4 r;
    r[0] = a[0] * b[0].x + a[1] * b[0].y + a[2] * b[0].z;
    r[1] = a[0] * b[1].x + a[1] * b[1].y + a[2] * b[1].z;
    r[2] = a[0] * b[2].x + a[1] * b[2].y + a[2] * b[2].z;
    r[3] = a[0] * b[3].x + a[1] * b[3].y + a[2] * b[3].z + a[3];
    return r;
}

}  // namespace sinew::animation::detail
