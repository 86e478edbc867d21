#include <sinew/animation/skinning.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace sinew::animation {

namespace {

// GCC/Clang vector extensions: SSE on x86, NEON on ARM, no intrinsics headers.
typedef float f4 __attribute__((vector_size(16)));

inline f4 load4(const float* p) {
    f4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline f4 splat(float x) { return f4{x, x, x, x}; }
inline f4 yzx(f4 v) { return __builtin_shufflevector(v, v, 1, 2, 0, 3); }
inline f4 cross(f4 a, f4 b) {  // w is garbage-free: 0 when inputs' w are equal
    return yzx(a * yzx(b) - yzx(a) * b);
}
inline float hsum3(f4 v) { return v[0] + v[1] + v[2]; }

}  // namespace

bool to_dual_quaternions(std::span<const glm::mat4> palette, std::span<DualQuat> out) {
    if (out.size() < palette.size()) return false;
    for (std::size_t i = 0; i < palette.size(); ++i) {
        glm::mat3 a(palette[i]);
        // Orthonormalise (Gram-Schmidt) so scale does not leak into the rotation.
        glm::vec3 x = glm::normalize(a[0]);
        glm::vec3 y = glm::normalize(a[1] - x * glm::dot(x, a[1]));
        glm::vec3 z = glm::cross(x, y);
        glm::quat r = glm::normalize(glm::quat_cast(glm::mat3(x, y, z)));
        glm::vec3 t(palette[i][3]);
        out[i].real = r;
        out[i].dual = glm::quat(0.0f, t.x, t.y, t.z) * r * 0.5f;
    }
    return true;
}

bool SkinningJob::validate() const {
    std::size_t n = positions.size();
    if (out_positions.size() < n || joint_slots.size() < n || weights.size() < n) return false;
    if (!normals.empty() && (normals.size() < n || out_normals.size() < n)) return false;
    std::size_t slots = method == SkinningMethod::linear ? palette.size() : dual_quaternions.size();
    if (slots == 0) return false;
    for (std::size_t v = 0; v < n; ++v)
        for (int i = 0; i < 4; ++i)
            if (joint_slots[v][i] >= slots) return false;
    return true;
}

namespace {

void skin_linear(const SkinningJob& job) {
    const std::size_t n = job.positions.size();
    const float* pal = &job.palette[0][0][0];
    const std::uint32_t last = std::uint32_t(job.palette.size() - 1);
    const bool with_normals = !job.normals.empty();
    for (std::size_t v = 0; v < n; ++v) {
        const glm::u16vec4 s = job.joint_slots[v];
        const glm::vec4 w = job.weights[v];
        const float* m0 = pal + 16 * std::min<std::uint32_t>(s.x, last);
        const float* m1 = pal + 16 * std::min<std::uint32_t>(s.y, last);
        const float* m2 = pal + 16 * std::min<std::uint32_t>(s.z, last);
        const float* m3 = pal + 16 * std::min<std::uint32_t>(s.w, last);
        const f4 w0 = splat(w.x), w1 = splat(w.y), w2 = splat(w.z), w3 = splat(w.w);
        // Blended matrix, column by column.
        f4 c0 = load4(m0) * w0 + load4(m1) * w1 + load4(m2) * w2 + load4(m3) * w3;
        f4 c1 = load4(m0 + 4) * w0 + load4(m1 + 4) * w1 + load4(m2 + 4) * w2 + load4(m3 + 4) * w3;
        f4 c2 = load4(m0 + 8) * w0 + load4(m1 + 8) * w1 + load4(m2 + 8) * w2 + load4(m3 + 8) * w3;
        f4 c3 = load4(m0 + 12) * w0 + load4(m1 + 12) * w1 + load4(m2 + 12) * w2 + load4(m3 + 12) * w3;
        const glm::vec3 p = job.positions[v];
        f4 q = c0 * splat(p.x) + c1 * splat(p.y) + c2 * splat(p.z) + c3;
        job.out_positions[v] = glm::vec3(q[0], q[1], q[2]);
        if (with_normals) {
            // cofactor(A) = det(A) * inverse(A)^T, columns c1xc2, c2xc0, c0xc1: exact for any
            // scale, where the blended 3x3 alone is right only for uniform scale.
            const glm::vec3 nv = job.normals[v];
            f4 x0 = cross(c1, c2), x1 = cross(c2, c0), x2 = cross(c0, c1);
            f4 r = x0 * splat(nv.x) + x1 * splat(nv.y) + x2 * splat(nv.z);
            float det = hsum3(c0 * x0);
            float len2 = hsum3(r * r);
            float scale = len2 > 0.0f ? 1.0f / std::sqrt(len2) : 0.0f;
            scale = det < 0.0f ? -scale : scale;
            job.out_normals[v] = glm::vec3(r[0] * scale, r[1] * scale, r[2] * scale);
        }
    }
}

void skin_dual_quaternion(const SkinningJob& job) {
    const std::size_t n = job.positions.size();
    const std::uint32_t last = std::uint32_t(job.dual_quaternions.size() - 1);
    const bool with_normals = !job.normals.empty();
    for (std::size_t v = 0; v < n; ++v) {
        const glm::u16vec4 s = job.joint_slots[v];
        const glm::vec4 w = job.weights[v];
        const DualQuat& d0 = job.dual_quaternions[std::min<std::uint32_t>(s.x, last)];
        glm::quat real = d0.real * w.x, dual = d0.dual * w.x;
        for (int i = 1; i < 4; ++i) {
            if (w[i] == 0.0f) continue;
            const DualQuat& d = job.dual_quaternions[std::min<std::uint32_t>(s[i], last)];
            // Antipodal quaternions: blend along the short way round.
            float wi = glm::dot(d0.real, d.real) < 0.0f ? -w[i] : w[i];
            real = real + d.real * wi;
            dual = dual + d.dual * wi;
        }
        float len = glm::length(real);
        if (!(len > 0.0f)) {
            real = glm::quat(1, 0, 0, 0);
            dual = glm::quat(0, 0, 0, 0);
            len = 1.0f;
        }
        real = real / len;
        dual = dual / len;
        // Translation t = 2 * dual * conjugate(real), after removing dual's part along real.
        glm::quat t = dual * glm::conjugate(real) * 2.0f;
        const glm::vec3 p = job.positions[v];
        job.out_positions[v] = real * p + glm::vec3(t.x, t.y, t.z);
        if (with_normals) job.out_normals[v] = glm::normalize(real * job.normals[v]);
    }
}

}  // namespace

bool SkinningJob::run() const {
    std::size_t n = positions.size();
    if (out_positions.size() < n || joint_slots.size() < n || weights.size() < n) return false;
    if (!normals.empty() && (normals.size() < n || out_normals.size() < n)) return false;
    if (method == SkinningMethod::linear) {
        if (palette.empty()) return false;
        skin_linear(*this);
    } else {
        if (dual_quaternions.empty()) return false;
        skin_dual_quaternion(*this);
    }
    return true;
}

}  // namespace sinew::animation
