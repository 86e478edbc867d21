#pragma once
// 4-wide float helpers for the joint jobs (private to the library): GCC/Clang vector
// extensions, SSE2 on x86-64 and NEON on ARM, so the code is the same on every machine. Loads
// and stores go through memcpy: no alignment is assumed of the caller's spans.
#include <glm/glm.hpp>

#include <cstdint>
#include <cstring>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace sinew::animation::simd {

typedef float f4 __attribute__((vector_size(16)));
typedef std::int32_t i4 __attribute__((vector_size(16)));

#define SINEW_SIMD_INLINE inline __attribute__((always_inline))


SINEW_SIMD_INLINE f4 load4(const float* p) {
    f4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
// Two consecutive vec3 (6 floats from p) as (p[0..2], junk) and (p[3..5], junk): two loads
// that stay inside the 6 floats, and a shuffle (a 12-byte load would go through the stack).
SINEW_SIMD_INLINE void load_pair3(const float* p, f4& first, f4& second) {
    first = load4(p);
    const f4 tail = load4(p + 2);
    second = __builtin_shufflevector(tail, tail, 1, 2, 3, 3);
}
SINEW_SIMD_INLINE void store4(float* p, const f4& v) { std::memcpy(p, &v, sizeof v); }
// x, y as one 8-byte store and z from its lane (a 12-byte memcpy goes through the stack).
SINEW_SIMD_INLINE void store3(float* p, const f4& v) {
    std::memcpy(p, &v, 2 * sizeof(float));
    const float z = v[2];
    std::memcpy(p + 2, &z, sizeof(float));
}
SINEW_SIMD_INLINE f4 splat(float x) { return f4{x, x, x, x}; }

// Lanes of b where mask is set, else of a.
SINEW_SIMD_INLINE f4 select(const i4& mask, const f4& a, const f4& b) {
    return f4((i4(b) & mask) | (i4(a) & ~mask));
}

SINEW_SIMD_INLINE f4 sqrt4(const f4& v) {
#if defined(__SSE__)
    return f4(_mm_sqrt_ps(v));
#else
    return f4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}

// In-place 4x4 transpose of (a, b, c, d) as rows.
SINEW_SIMD_INLINE void transpose(f4& a, f4& b, f4& c, f4& d) {
    const f4 ab_lo = __builtin_shufflevector(a, b, 0, 4, 1, 5), ab_hi = __builtin_shufflevector(a, b, 2, 6, 3, 7);
    const f4 cd_lo = __builtin_shufflevector(c, d, 0, 4, 1, 5), cd_hi = __builtin_shufflevector(c, d, 2, 6, 3, 7);
    a = __builtin_shufflevector(ab_lo, cd_lo, 0, 1, 4, 5);
    b = __builtin_shufflevector(ab_lo, cd_lo, 2, 3, 6, 7);
    c = __builtin_shufflevector(ab_hi, cd_hi, 0, 1, 4, 5);
    d = __builtin_shufflevector(ab_hi, cd_hi, 2, 3, 6, 7);
}

// An affine matrix as 4 columns in registers.
struct Affine4 {
    f4 c[4];
};

SINEW_SIMD_INLINE Affine4 load(const glm::mat4& m) {
    const float* p = &m[0][0];
    return {{load4(p), load4(p + 4), load4(p + 8), load4(p + 12)}};
}
SINEW_SIMD_INLINE void store(glm::mat4& m, const Affine4& a) {
    float* p = &m[0][0];
    store4(p, a.c[0]);
    store4(p + 4, a.c[1]);
    store4(p + 8, a.c[2]);
    store4(p + 12, a.c[3]);
}

// a * b for affine matrices (last row 0 0 0 1): 12 of the 16 column products.
SINEW_SIMD_INLINE Affine4 multiply(const Affine4& a, const Affine4& b) {
    Affine4 r;
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) {
        const f4& col = b.c[k];
        r.c[k] = a.c[0] * __builtin_shufflevector(col, col, 0, 0, 0, 0) +
                 a.c[1] * __builtin_shufflevector(col, col, 1, 1, 1, 1) +
                 a.c[2] * __builtin_shufflevector(col, col, 2, 2, 2, 2);
    }
    r.c[3] += a.c[3];
    return r;
}

// a * b with b's entries read from memory one at a time, entry (column k, row r) at
// b[k * cs + r * rs]: in a SINEW_AVX2 function (wide.hpp) each is a broadcast load, no shuffle,
// and each sum one fused multiply-add. Every sum has one product, so the contraction is the
// same wherever it is inlined (paths meant to agree to the bit do); on the baseline the
// arithmetic is multiply()'s.
template <int cs, int rs>
SINEW_SIMD_INLINE Affine4 multiply_broadcast(const Affine4& a, const float* b) {
    Affine4 r;
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) {
        f4 sum = a.c[0] * splat(b[k * cs]);
        sum = sum + a.c[1] * splat(b[k * cs + rs]);
        r.c[k] = sum + a.c[2] * splat(b[k * cs + 2 * rs]);
    }
    r.c[3] += a.c[3];
    return r;
}

// a * b the level's way: Wide (inlined into a SINEW_AVX2 function) broadcasts b from memory,
// the baseline shuffles it in registers. Jobs that must agree to the bit on one level (the
// palette fused into local-to-model and PaletteJob) both take it.
template <bool Wide>
SINEW_SIMD_INLINE Affine4 multiply_by(const Affine4& a, const glm::mat4& b) {
    if constexpr (Wide)
        return multiply_broadcast<4, 1>(a, &b[0][0]);
    else
        return multiply(a, load(b));
}

// The first three rows of an affine matrix (what AffineRows holds): 48 bytes to p.
SINEW_SIMD_INLINE void store_rows(float* p, const Affine4& a) {
    f4 r0 = a.c[0], r1 = a.c[1], r2 = a.c[2], r3 = a.c[3];
    transpose(r0, r1, r2, r3);
    store4(p, r0);
    store4(p + 4, r1);
    store4(p + 8, r2);
}

}  // namespace sinew::animation::simd
