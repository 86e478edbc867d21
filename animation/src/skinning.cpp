#include <sinew/animation/skinning.hpp>

#include <sinew/animation/isa.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace sinew::animation {

namespace {

// GCC/Clang vector extensions: SSE on x86, NEON on ARM; an intrinsic only for sqrt.
typedef float f4 __attribute__((vector_size(16)));

inline f4 load4(const float* p) {
    f4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline f4 splat(float x) { return f4{x, x, x, x}; }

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

// ---- linear blend, a block of 4 or 8 vertices at a time ----
//
// Each vertex blends its four palette matrices column by column as before; the blended
// matrices of a block are then transposed so that the position, the cofactor and the
// normalisation run one vertex per lane: no horizontal sums, one sqrt and one divide per
// block. 4 vertices a block with the build's baseline (SSE2 on x86-64), 8 with AVX2 + FMA
// where the CPU has them, chosen at run time, so one binary serves both.

typedef std::int32_t i4 __attribute__((vector_size(16)));

#define SINEW_INLINE inline __attribute__((always_inline))

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(SINEW_NO_AVX2)
#define SINEW_HAVE_AVX2 1
#define SINEW_AVX2 __attribute__((target("arch=x86-64-v3")))
typedef float f8 __attribute__((vector_size(32)));
typedef std::int32_t i8 __attribute__((vector_size(32)));
// The 8-float helpers are only ever inlined into SINEW_AVX2 functions; GCC's note about
// passing 32-byte vectors without AVX concerns out-of-line calls, which never happen.
#pragma GCC diagnostic ignored "-Wpsabi"
#else
#define SINEW_HAVE_AVX2 0
#endif

// (a[i], a[j], b[k], b[l]) in each 128-bit lane, what shufps does.
template <int i, int j, int k, int l>
SINEW_INLINE f4 shufps(const f4& a, const f4& b) {
    return __builtin_shufflevector(a, b, i, j, 4 + k, 4 + l);
}
SINEW_INLINE f4 unpacklo(const f4& a, const f4& b) { return __builtin_shufflevector(a, b, 0, 4, 1, 5); }
SINEW_INLINE f4 unpackhi(const f4& a, const f4& b) { return __builtin_shufflevector(a, b, 2, 6, 3, 7); }
#if SINEW_HAVE_AVX2
template <int i, int j, int k, int l>
SINEW_INLINE f8 shufps(const f8& a, const f8& b) {
    return __builtin_shufflevector(a, b, i, j, 8 + k, 8 + l, 4 + i, 4 + j, 12 + k, 12 + l);
}
SINEW_INLINE f8 unpacklo(const f8& a, const f8& b) { return __builtin_shufflevector(a, b, 0, 8, 1, 9, 4, 12, 5, 13); }
SINEW_INLINE f8 unpackhi(const f8& a, const f8& b) { return __builtin_shufflevector(a, b, 2, 10, 3, 11, 6, 14, 7, 15); }
SINEW_INLINE f8 load8(const float* p) {
    f8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
SINEW_INLINE f8 join(const f4& lo, const f4& hi) { return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7); }
SINEW_INLINE f8 low_lanes(const f8& a, const f8& b) { return __builtin_shufflevector(a, b, 0, 1, 2, 3, 8, 9, 10, 11); }
SINEW_INLINE f8 high_lanes(const f8& a, const f8& b) { return __builtin_shufflevector(a, b, 4, 5, 6, 7, 12, 13, 14, 15); }
#endif

// Rows 0..2 of the 4x4 transpose of (a, b, c, d), in each 128-bit lane.
template <class V>
SINEW_INLINE void transpose3(const V& a, const V& b, const V& c, const V& d, V& r0, V& r1, V& r2) {
    const V ab_lo = unpacklo(a, b), cd_lo = unpacklo(c, d), ab_hi = unpackhi(a, b), cd_hi = unpackhi(c, d);
    r0 = shufps<0, 1, 0, 1>(ab_lo, cd_lo);
    r1 = shufps<2, 3, 2, 3>(ab_lo, cd_lo);
    r2 = shufps<0, 1, 0, 1>(ab_hi, cd_hi);
}

// 4 packed vec3 (x0y0z0x1 y1z1x2y2 z2x3y3z3) <-> x, y, z of 4 vertices, in each 128-bit lane.
template <class V>
SINEW_INLINE void deinterleave(const V& a, const V& b, const V& c, V& x, V& y, V& z) {
    x = shufps<0, 3, 0, 2>(a, shufps<2, 2, 1, 1>(b, c));
    y = shufps<0, 2, 0, 2>(shufps<1, 1, 0, 0>(a, b), shufps<3, 3, 2, 2>(b, c));
    z = shufps<0, 2, 0, 3>(shufps<2, 2, 1, 1>(a, b), c);
}
template <class V>
SINEW_INLINE void interleave(const V& x, const V& y, const V& z, V& a, V& b, V& c) {
    a = shufps<0, 2, 0, 2>(shufps<0, 0, 0, 0>(x, y), shufps<0, 0, 1, 1>(z, x));
    b = shufps<0, 2, 0, 2>(shufps<1, 1, 1, 1>(y, z), shufps<2, 2, 2, 2>(x, y));
    c = shufps<0, 2, 0, 2>(shufps<2, 2, 3, 3>(z, x), shufps<3, 3, 3, 3>(y, z));
}

SINEW_INLINE void load_xyz(const float* p, f4& x, f4& y, f4& z) {
    deinterleave(load4(p), load4(p + 4), load4(p + 8), x, y, z);
}
SINEW_INLINE void store_xyz(float* p, const f4& x, const f4& y, const f4& z) {
    f4 abc[3];
    interleave(x, y, z, abc[0], abc[1], abc[2]);
    std::memcpy(p, abc, sizeof abc);
}
#if SINEW_HAVE_AVX2
// 8 vertices: the low 128-bit lane holds vertices 0..3 (floats 0..11), the high one 4..7.
SINEW_INLINE void load_xyz(const float* p, f8& x, f8& y, f8& z) {
    deinterleave(join(load4(p), load4(p + 12)), join(load4(p + 4), load4(p + 16)), join(load4(p + 8), load4(p + 20)),
                 x, y, z);
}
SINEW_INLINE void store_xyz(float* p, const f8& x, const f8& y, const f8& z) {
    f8 a, b, c;
    interleave(x, y, z, a, b, c);
    const f4 parts[6] = {__builtin_shufflevector(a, a, 0, 1, 2, 3), __builtin_shufflevector(b, b, 0, 1, 2, 3),
                         __builtin_shufflevector(c, c, 0, 1, 2, 3), __builtin_shufflevector(a, a, 4, 5, 6, 7),
                         __builtin_shufflevector(b, b, 4, 5, 6, 7), __builtin_shufflevector(c, c, 4, 5, 6, 7)};
    std::memcpy(p, parts, sizeof parts);
}
#endif

// Position and unit normal from the blended matrices e[row][column], one vertex per lane.
// recip(len2, out) sets out = 1 / sqrt(len2) lane by lane (the caller's instruction set).
template <bool Normals, class V, class I, class Recip>
SINEW_INLINE void transform_block(const V (&e)[3][4], const float* pos, const float* nrm, float* out_p, float* out_n,
                                  Recip recip) {
    V px, py, pz;
    load_xyz(pos, px, py, pz);
    V nx, ny, nz;
    if constexpr (Normals) load_xyz(nrm, nx, ny, nz);
    const V qx = e[0][0] * px + e[0][1] * py + e[0][2] * pz + e[0][3];
    const V qy = e[1][0] * px + e[1][1] * py + e[1][2] * pz + e[1][3];
    const V qz = e[2][0] * px + e[2][1] * py + e[2][2] * pz + e[2][3];
    if constexpr (Normals) {
        // cofactor(A) = det(A) * inverse(A)^T, columns c1xc2, c2xc0, c0xc1: exact for any
        // scale, where the blended 3x3 alone is right only for uniform scale.
        const V &ax = e[0][0], &ay = e[1][0], &az = e[2][0];  // c0
        const V &bx = e[0][1], &by = e[1][1], &bz = e[2][1];  // c1
        const V &cx = e[0][2], &cy = e[1][2], &cz = e[2][2];  // c2
        const V x0x = by * cz - bz * cy, x0y = bz * cx - bx * cz, x0z = bx * cy - by * cx;  // c1 x c2
        const V x1x = cy * az - cz * ay, x1y = cz * ax - cx * az, x1z = cx * ay - cy * ax;  // c2 x c0
        const V x2x = ay * bz - az * by, x2y = az * bx - ax * bz, x2z = ax * by - ay * bx;  // c0 x c1
        const V rx = x0x * nx + x1x * ny + x2x * nz;
        const V ry = x0y * nx + x1y * ny + x2y * nz;
        const V rz = x0z * nx + x1z * ny + x2z * nz;
        const V det = ax * x0x + ay * x0y + az * x0z;
        const V len2 = rx * rx + ry * ry + rz * rz;
        V inv;
        recip(len2, inv);
        // 0 for a zero (or NaN) length; a mirrored blend (det < 0) flips the cofactor's
        // normal, so flip it back.
        const V zero{};
        const V scale = V((I(len2 > zero) & I(inv)) ^ (I(det < zero) & (I{} + INT32_MIN)));
        store_xyz(out_n, rx * scale, ry * scale, rz * scale);
    }
    store_xyz(out_p, qx, qy, qz);
}

// A block reads all of its input before it writes, so in-place skinning works.
template <bool Normals>
SINEW_INLINE void skin_block4(const float* pal, std::uint32_t last, const std::uint16_t* slots, const float* weights,
                              const float* pos, const float* nrm, float* out_p, float* out_n) {
    f4 blended[4][4];  // [vertex][column]
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) {
        const std::uint16_t* s = slots + 4 * k;
        const float* m0 = pal + 16 * std::min<std::uint32_t>(s[0], last);
        const float* m1 = pal + 16 * std::min<std::uint32_t>(s[1], last);
        const float* m2 = pal + 16 * std::min<std::uint32_t>(s[2], last);
        const float* m3 = pal + 16 * std::min<std::uint32_t>(s[3], last);
        const f4 w0 = splat(weights[4 * k]), w1 = splat(weights[4 * k + 1]), w2 = splat(weights[4 * k + 2]),
                 w3 = splat(weights[4 * k + 3]);
#pragma GCC unroll 4
        for (int c = 0; c < 4; ++c)
            blended[k][c] = load4(m0 + 4 * c) * w0 + load4(m1 + 4 * c) * w1 + load4(m2 + 4 * c) * w2 +
                            load4(m3 + 4 * c) * w3;
    }
    f4 e[3][4];
    for (int c = 0; c < 4; ++c)
        transpose3(blended[0][c], blended[1][c], blended[2][c], blended[3][c], e[0][c], e[1][c], e[2][c]);
    transform_block<Normals, f4, i4>(e, pos, nrm, out_p, out_n, [](const f4& len2, f4& inv) {
#if defined(__SSE__)
        inv = splat(1.0f) / f4(_mm_sqrt_ps(len2));
#else
        for (int k = 0; k < 4; ++k) inv[k] = 1.0f / std::sqrt(len2[k]);
#endif
    });
}

#if SINEW_HAVE_AVX2
// 8 vertices; a vertex's blended columns as two 8-float vectors, c0|c1 and c2|c3.
template <bool Normals>
SINEW_INLINE SINEW_AVX2 void skin_block8(const float* pal, std::uint32_t last, const std::uint16_t* slots,
                                         const float* weights, const float* pos, const float* nrm, float* out_p,
                                         float* out_n) {
    f8 blended[2][8];  // [column pair][vertex]
#pragma GCC unroll 8
    for (int k = 0; k < 8; ++k) {
        const std::uint16_t* s = slots + 4 * k;
        const float* m0 = pal + 16 * std::min<std::uint32_t>(s[0], last);
        const float* m1 = pal + 16 * std::min<std::uint32_t>(s[1], last);
        const float* m2 = pal + 16 * std::min<std::uint32_t>(s[2], last);
        const float* m3 = pal + 16 * std::min<std::uint32_t>(s[3], last);
        const f8 w0 = f8{} + weights[4 * k], w1 = f8{} + weights[4 * k + 1], w2 = f8{} + weights[4 * k + 2],
                 w3 = f8{} + weights[4 * k + 3];
        blended[0][k] = load8(m0) * w0 + load8(m1) * w1 + load8(m2) * w2 + load8(m3) * w3;
        blended[1][k] = load8(m0 + 8) * w0 + load8(m1 + 8) * w1 + load8(m2 + 8) * w2 + load8(m3 + 8) * w3;
    }
    f8 e[3][4];
    for (int pair = 0; pair < 2; ++pair) {
        const f8* m = blended[pair];
        f8 a[3], b[3];  // lanes: column 2 pair | column 2 pair + 1; a for vertices 0..3, b 4..7
        transpose3(m[0], m[1], m[2], m[3], a[0], a[1], a[2]);
        transpose3(m[4], m[5], m[6], m[7], b[0], b[1], b[2]);
        for (int row = 0; row < 3; ++row) {
            e[row][2 * pair] = low_lanes(a[row], b[row]);
            e[row][2 * pair + 1] = high_lanes(a[row], b[row]);
        }
    }
    transform_block<Normals, f8, i8>(e, pos, nrm, out_p, out_n, [](const f8& len2, f8& inv) SINEW_AVX2 {
        inv = (f8{} + 1.0f) / f8(_mm256_sqrt_ps(len2));
    });
}
#endif

struct LinearArgs {
    const float* palette;  // 16 floats a slot
    std::uint32_t last;    // highest slot
    const std::uint16_t* slots;
    const float* weights;
    const float* positions;
    const float* normals;  // null: positions only
    float* out_positions;
    float* out_normals;
    std::size_t count;
};

// block(slots, weights, positions, normals, out positions, out normals) skins `width`
// vertices; the last 1 to width - 1 go through a padded block, so that they get the same
// arithmetic.
template <int width, bool Normals, class Block>
SINEW_INLINE void skin_blocks(const LinearArgs& args, Block block) {
    const LinearArgs a = args;  // a copy: the output stores could alias `args`, not locals
    const std::size_t full = a.count - a.count % width;
    for (std::size_t v = 0; v < full; v += width)
        block(a.slots + 4 * v, a.weights + 4 * v, a.positions + 3 * v, Normals ? a.normals + 3 * v : nullptr,
              a.out_positions + 3 * v, Normals ? a.out_normals + 3 * v : nullptr);
    const std::size_t rest = a.count - full;
    if (rest == 0) return;
    std::uint16_t slots[4 * width];
    float weights[4 * width], pos[3 * width], nrm[3 * width], out_p[3 * width], out_n[3 * width];
    for (std::size_t k = 0; k < std::size_t(width); ++k) {
        const std::size_t v = full + std::min(k, rest - 1);
        std::memcpy(slots + 4 * k, a.slots + 4 * v, 4 * sizeof(std::uint16_t));
        std::memcpy(weights + 4 * k, a.weights + 4 * v, 4 * sizeof(float));
        std::memcpy(pos + 3 * k, a.positions + 3 * v, 3 * sizeof(float));
        if (Normals) std::memcpy(nrm + 3 * k, a.normals + 3 * v, 3 * sizeof(float));
    }
    block(slots, weights, pos, nrm, out_p, out_n);
    std::memcpy(a.out_positions + 3 * full, out_p, 3 * rest * sizeof(float));
    if (Normals) std::memcpy(a.out_normals + 3 * full, out_n, 3 * rest * sizeof(float));
}

template <bool Normals>
void skin_linear4(const LinearArgs& a) {
    skin_blocks<4, Normals>(a, [&](const std::uint16_t* s, const float* w, const float* p, const float* n, float* op,
                                   float* on) { skin_block4<Normals>(a.palette, a.last, s, w, p, n, op, on); });
}

#if SINEW_HAVE_AVX2
template <bool Normals>
SINEW_AVX2 void skin_linear8(const LinearArgs& a) {
    skin_blocks<8, Normals>(a, [&](const std::uint16_t* s, const float* w, const float* p, const float* n, float* op,
                                   float* on) SINEW_AVX2 { skin_block8<Normals>(a.palette, a.last, s, w, p, n, op, on); });
}
#endif

template <bool Normals>
void skin_linear_dispatch(const LinearArgs& a) {
#if SINEW_HAVE_AVX2
    if (avx2_fma_active()) return skin_linear8<Normals>(a);
#endif
    skin_linear4<Normals>(a);
}

void skin_linear(const SkinningJob& job) {
    static_assert(sizeof(glm::u16vec4) == 8 && sizeof(glm::vec4) == 16 && sizeof(glm::vec3) == 12 &&
                  sizeof(glm::mat4) == 64);
    const bool with_normals = !job.normals.empty();
    const LinearArgs a{&job.palette[0][0][0],
                       std::uint32_t(job.palette.size() - 1),
                       &job.joint_slots[0].x,
                       &job.weights[0].x,
                       &job.positions[0].x,
                       with_normals ? &job.normals[0].x : nullptr,
                       &job.out_positions[0].x,
                       with_normals ? &job.out_normals[0].x : nullptr,
                       job.positions.size()};
    if (with_normals)
        skin_linear_dispatch<true>(a);
    else
        skin_linear_dispatch<false>(a);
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
        if (n != 0) skin_linear(*this);
    } else {
        if (dual_quaternions.empty()) return false;
        skin_dual_quaternion(*this);
    }
    return true;
}

}  // namespace sinew::animation
