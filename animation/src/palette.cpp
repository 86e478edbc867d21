#include <sinew/animation/palette.hpp>

#include "simd4.hpp"
#include "wide.hpp"

#include <algorithm>
#include <cmath>

namespace sinew::animation {

AffineRows to_rows(const glm::mat4& m) {
    AffineRows r;
    for (int i = 0; i < 3; ++i) r.rows[i] = glm::vec4(m[0][i], m[1][i], m[2][i], m[3][i]);
    return r;
}

glm::mat4 from_rows(const AffineRows& r) {
    glm::mat4 m(1.0f);
    for (int c = 0; c < 4; ++c)
        for (int i = 0; i < 3; ++i) m[c][i] = r.rows[i][c];
    return m;
}

glm::mat3 normal_matrix(const glm::mat4& affine) {
    glm::mat3 a(affine);
    float l0 = glm::dot(a[0], a[0]), l1 = glm::dot(a[1], a[1]), l2 = glm::dot(a[2], a[2]);
    float largest = std::max({l0, l1, l2});
    float tol = 1e-5f * largest;
    bool orthogonal = std::abs(glm::dot(a[0], a[1])) <= tol && std::abs(glm::dot(a[0], a[2])) <= tol &&
                      std::abs(glm::dot(a[1], a[2])) <= tol;
    if (orthogonal && std::abs(l0 - l1) <= tol && std::abs(l0 - l2) <= tol && l0 > 0.0f) {
        float inv = 1.0f / std::sqrt(l0);
        return a * inv;  // (s R)^-T = R / s; normalised: R
    }
    float det = glm::determinant(a);
    if (det == 0.0f || !std::isfinite(det)) return a;
    return glm::transpose(glm::inverse(a));
}

bool PaletteJob::validate() const {
    std::size_t n = joints.size();
    if (inverse_bind.size() < n) return false;
    if (palette.empty() && rows.empty() && normals.empty()) return false;
    if (!palette.empty() && palette.size() < n) return false;
    if (!rows.empty() && rows.size() < n) return false;
    if (!normals.empty() && normals.size() < n) return false;
    for (std::uint16_t j : joints)
        if (j >= models.size()) return false;
    return true;
}

namespace {

template <bool Wide>
SINEW_SIMD_INLINE void run_job(const PaletteJob& job) {
    const std::size_t n = job.joints.size();
    const glm::mat4* model = job.models.data();
    const std::uint16_t* joint = job.joints.data();
    const glm::mat4* inverse = job.inverse_bind.data();
    // The two common requests get a loop of their own: nothing but the multiply and the store.
    if (job.normals.empty() && job.rows.empty()) {
        glm::mat4* out = job.palette.data();
        for (std::size_t s = 0; s < n; ++s) simd::store(out[s], simd::multiply_by<Wide>(simd::load(model[joint[s]]), inverse[s]));
        return;
    }
    if (job.normals.empty() && job.palette.empty()) {
        AffineRows* out = job.rows.data();
        for (std::size_t s = 0; s < n; ++s) simd::store_rows(&out[s].rows[0].x, simd::multiply_by<Wide>(simd::load(model[joint[s]]), inverse[s]));
        return;
    }
    for (std::size_t s = 0; s < n; ++s) {
        const simd::Affine4 m = simd::multiply_by<Wide>(simd::load(model[joint[s]]), inverse[s]);
        if (!job.palette.empty()) simd::store(job.palette[s], m);
        if (!job.rows.empty()) simd::store_rows(&job.rows[s].rows[0].x, m);
        if (!job.normals.empty()) {
            glm::mat4 full;
            simd::store(full, m);
            job.normals[s] = normal_matrix(full);
        }
    }
}

#if SINEW_HAVE_AVX2
SINEW_AVX2 void run_job_avx2(const PaletteJob& job) { run_job<true>(job); }
#endif

}  // namespace

bool PaletteJob::run() const {
    if (!validate()) return false;
    SINEW_AVX2_OR(run_job_avx2(*this), run_job<false>(*this));
    return true;
}

}  // namespace sinew::animation
