#pragma once
// Affine and playback helpers shared by the jobs (private to the library).
#include <sinew/animation/transform.hpp>

#include <glm/gtc/quaternion.hpp>

#include <cmath>

namespace sinew::animation::detail {

// Is looping playback time t (duration d > 0) within 2^53 loops of 0? Past that a double no
// longer tells one loop from the next and a loop count does not fit a 64-bit integer: root
// motion and track triggering refuse such times.
inline bool loops_fit(double t, double d) { return std::abs(std::floor(t / d)) <= 9007199254740992.0; }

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

// The rotation of an affine matrix: its columns normalised (a mirror folded into x), as a
// unit quaternion. Exact for rotation times scale; shear is lost.
inline glm::quat rotation_of(const glm::mat4& m) {
    glm::mat3 r(m);
    for (int c = 0; c < 3; ++c) {
        const float len = std::sqrt(glm::dot(r[c], r[c]));
        if (len > 1e-20f) r[c] /= len;
    }
    if (glm::determinant(r) < 0.0f) r[0] = -r[0];
    return glm::normalize(glm::quat_cast(r));
}

// The shortest turn taking unit vector a to unit vector b; half a turn about some axis
// perpendicular to a when they are opposite.
inline glm::quat from_to(const glm::vec3& a, const glm::vec3& b) {
    const float c = glm::dot(a, b);
    if (c < -0.999999f) {
        glm::vec3 axis = glm::cross(std::abs(a.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0), a);
        return glm::quat(0.0f, glm::normalize(axis));
    }
    const glm::vec3 axis = glm::cross(a, b);
    return glm::normalize(glm::quat(1.0f + c, axis.x, axis.y, axis.z));
}

// Inverse of an affine matrix: the 3x3's inverse, and the translation brought back through it.
inline glm::mat4 affine_inverse(const glm::mat4& m) {
    const glm::mat3 inv = glm::inverse(glm::mat3(m));
    glm::mat4 r(inv);
    r[3] = glm::vec4(-(inv * glm::vec3(m[3])), 1.0f);
    return r;
}

inline bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace sinew::animation::detail
