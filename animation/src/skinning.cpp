#include <sinew/animation/skinning.hpp>

#include "wide.hpp"

#include <sinew/animation/isa.hpp>

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>

#if defined(__x86_64__) || defined(__i386__)
// GCC 12's AVX-512 headers start some intrinsics from an undefined vector (x = x) and then
// warn, after inlining, at those lines: silenced for the headers' lines alone.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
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

namespace {

// A unit vector orthogonal to unit u: u crossed with the axis least along it.
glm::vec3 any_orthogonal(const glm::vec3& u) {
    const glm::vec3 a = glm::abs(u);
    const glm::vec3 axis = a.x <= a.y && a.x <= a.z ? glm::vec3(1, 0, 0) : a.y <= a.z ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
    return glm::normalize(glm::cross(u, axis));
}

}  // namespace

DualQuat to_dual_quaternion(const glm::mat4& affine) {
    const glm::mat3 a(affine);
    // Gram-Schmidt, a = R U: R's columns x, y, z, U's diagonal the scale. A column of (near)
    // zero length has no direction of its own: any one orthogonal to the others will do.
    constexpr float tiny = 1e-12f;
    const float l0 = glm::dot(a[0], a[0]);
    const glm::vec3 x = l0 > tiny ? a[0] / std::sqrt(l0) : glm::vec3(1, 0, 0);
    const glm::vec3 y1 = a[1] - x * glm::dot(x, a[1]);
    const float l1 = glm::dot(y1, y1);
    const glm::vec3 y = l1 > tiny ? y1 / std::sqrt(l1) : any_orthogonal(x);
    const glm::vec3 z = glm::cross(x, y);
    DualQuat out;
    out.real = glm::normalize(glm::quat_cast(glm::mat3(x, y, z)));
    out.scale = glm::vec3(glm::dot(x, a[0]), glm::dot(y, a[1]), glm::dot(z, a[2]));
    const glm::vec3 t(affine[3]);
    out.dual = glm::quat(0.0f, t.x, t.y, t.z) * out.real * 0.5f;
    return out;
}

bool to_dual_quaternions(std::span<const glm::mat4> palette, std::span<DualQuat> out) {
    if (out.size() < palette.size()) return false;
    for (std::size_t i = 0; i < palette.size(); ++i) out[i] = to_dual_quaternion(palette[i]);
    return true;
}

glm::mat4 to_matrix(const DualQuat& dq) {
    const glm::mat3 r = glm::mat3_cast(dq.real);
    const glm::quat t = dq.dual * glm::conjugate(dq.real) * 2.0f;
    glm::mat4 m(1.0f);
    for (int c = 0; c < 3; ++c) m[c] = glm::vec4(r[c] * dq.scale[c], 0.0f);
    m[3] = glm::vec4(t.x, t.y, t.z, 1.0f);
    return m;
}

AffineRows to_rows(const DualQuat& dq) {
    return {{glm::vec4(dq.real.x, dq.real.y, dq.real.z, dq.real.w), glm::vec4(dq.dual.x, dq.dual.y, dq.dual.z, dq.dual.w),
             glm::vec4(dq.scale, 0.0f)}};
}

DualQuat dual_quat_from_rows(const AffineRows& r) {
    const glm::vec4 &a = r.rows[0], &b = r.rows[1];
    return {glm::quat(a.w, a.x, a.y, a.z), glm::quat(b.w, b.x, b.y, b.z), glm::vec3(r.rows[2])};
}

namespace {

// ---- linear blend, a block of 4, 8 or 16 vertices at a time ----
//
// Each vertex blends its palette matrices column by column (the whole matrix in one 16-float
// vector with AVX-512, two 8-float halves, c0|c1 and c2|c3, with AVX2; four 4-float columns
// on the baseline); the blended matrices of a block are then transposed so that the position,
// the cofactor and the normalisation run one vertex per lane: no horizontal sums, no divide,
// one reciprocal square root estimate and a Newton step a block. 4 vertices a block with the
// build's baseline (SSE2 on x86-64), 8 with AVX2 + FMA, 16 with AVX-512, chosen at run time
// (active_isa()), so one binary serves all three. The block is bound by
// shuffles and multiplies rather than by memory, so every in-lane shuffle is a shufps: on
// current Intel cores it issues on two ports where unpcklps, movlhps and vpermilps issue on
// one (docs/DESIGN.md has the measurements).

typedef std::int32_t i4 __attribute__((vector_size(16)));

#define SINEW_INLINE inline __attribute__((always_inline))

#if SINEW_HAVE_AVX2
typedef float f8 __attribute__((vector_size(32)));
typedef std::int32_t i8 __attribute__((vector_size(32)));
// The 8-float helpers are only ever inlined into SINEW_AVX2 functions; GCC's note about
// passing 32-byte vectors without AVX concerns out-of-line calls, which never happen.
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
#if SINEW_HAVE_AVX512
typedef float f16 __attribute__((vector_size(64)));  // 16 floats (not half floats)
#endif

// (a[i], a[j], b[k], b[l]) in each 128-bit lane, what shufps does. The selections used here
// are chosen so that shufps is the only instruction for them (not (0, 1, 0, 1), which GCC
// emits as movlhps, nor unpcklps' and unpckhps' own).
template <int i, int j, int k, int l>
SINEW_INLINE f4 shufps(const f4& a, const f4& b) {
    return __builtin_shufflevector(a, b, i, j, 4 + k, 4 + l);
}
#if SINEW_HAVE_AVX2
template <int i, int j, int k, int l>
SINEW_INLINE f8 shufps(const f8& a, const f8& b) {
    return __builtin_shufflevector(a, b, i, j, 8 + k, 8 + l, 4 + i, 4 + j, 12 + k, 12 + l);
}
SINEW_INLINE f8 load8(const float* p) {
    f8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
SINEW_INLINE f8 join(const f4& lo, const f4& hi) { return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7); }
SINEW_INLINE f8 low_lanes(const f8& a, const f8& b) { return __builtin_shufflevector(a, b, 0, 1, 2, 3, 8, 9, 10, 11); }
SINEW_INLINE f8 high_lanes(const f8& a, const f8& b) { return __builtin_shufflevector(a, b, 4, 5, 6, 7, 12, 13, 14, 15); }
#endif
#if SINEW_HAVE_AVX512
template <int i, int j, int k, int l>
SINEW_INLINE f16 shufps(const f16& a, const f16& b) {
    return __builtin_shufflevector(a, b, i, j, 16 + k, 16 + l, 4 + i, 4 + j, 20 + k, 20 + l, 8 + i, 8 + j, 24 + k, 24 + l,
                                   12 + i, 12 + j, 28 + k, 28 + l);
}
SINEW_INLINE f16 load16(const float* p) {
    f16 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
SINEW_INLINE void store16(float* p, const f16& v) { std::memcpy(p, &v, sizeof v); }
// v, which the compiler can no longer fold into its user: a vector loaded this way takes a
// load of its own, and the instruction using it keeps its memory operand for another load
// (blend_block16). Not always_inline, like where_normal below.
inline SINEW_AVX512 f16 in_register(f16 v) {
    asm("" : "+v"(v));
    return v;
}
#endif

// a * b + c, a * b - c and c - a * b: one fused instruction each in the AVX2 + FMA functions
// (GCC contracts them there), two on the baseline. Contraction fuses a product into the sum
// it feeds; where both terms of a sum are products it may fuse either, and not the same one in
// every instantiation, so that paths meant to agree to the bit would not. So no sum here has
// two bare products: prod(a, b) is a * b, and where there is FMA a * b + 0, one fused
// instruction that is not itself a product.
template <class V>
SINEW_INLINE V madd(const V& a, const V& b, const V& c) {
    return a * b + c;
}
SINEW_INLINE f4 prod(const f4& a, const f4& b) {
#if defined(__FMA__)  // a build whose baseline has FMA
    return a * b + f4{};
#else
    return a * b;
#endif
}
#if SINEW_HAVE_AVX2
SINEW_INLINE f8 prod(const f8& a, const f8& b) { return a * b + f8{}; }
#endif
#if SINEW_HAVE_AVX512
SINEW_INLINE f16 prod(const f16& a, const f16& b) { return a * b + f16{}; }
#endif
template <class V>
SINEW_INLINE V msub(const V& a, const V& b, const V& c) {
    return a * b - c;
}
template <class V>
SINEW_INLINE V nmadd(const V& a, const V& b, const V& c) {
    return c - a * b;
}

// The baseline's estimate of 1 / sqrt(x) (exact on machines without one).
SINEW_INLINE f4 rsqrt_estimate4(const f4& x) {
#if defined(__SSE__)
    return f4(_mm_rsqrt_ps(x));
#else
    f4 r;
    for (int k = 0; k < 4; ++k) r[k] = 1.0f / std::sqrt(x[k]);
    return r;
#endif
}

// 1 / sqrt(x), lane by lane, for x a normal float (the callers mask out the rest): the
// estimate (12 bits on x86) and one Newton step y (3/2 - x/2 y^2), ordered so that no
// intermediate leaves the normal range; within 4e-7 of the exact value.
template <class V, class Estimate>
SINEW_INLINE V rsqrt(const V& x, Estimate estimate) {
    const V y = estimate(x);
    const V half_xy = (x * 0.5f) * y;
    return y * nmadd(half_xy, y, V{} + 1.5f);
}

// Rows 0..2 of the 4x4 transpose of (a, b, c, d), in each 128-bit lane: shufps alone.
template <class V>
SINEW_INLINE void transpose3(const V& a, const V& b, const V& c, const V& d, V& r0, V& r1, V& r2) {
    const V ab10 = shufps<1, 0, 1, 0>(a, b), cd10 = shufps<1, 0, 1, 0>(c, d);  // a1 a0 b1 b0, c1 c0 d1 d0
    const V ab32 = shufps<3, 2, 3, 2>(a, b), cd32 = shufps<3, 2, 3, 2>(c, d);  // a3 a2 b3 b2, c3 c2 d3 d2
    r0 = shufps<1, 3, 1, 3>(ab10, cd10);
    r1 = shufps<0, 2, 0, 2>(ab10, cd10);
    r2 = shufps<1, 3, 1, 3>(ab32, cd32);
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

SINEW_INLINE void store4(float* p, const f4& v) { std::memcpy(p, &v, sizeof v); }
SINEW_INLINE void load_xyz(const float* p, f4& x, f4& y, f4& z) {
    deinterleave(load4(p), load4(p + 4), load4(p + 8), x, y, z);
}
SINEW_INLINE void store_xyz(float* p, const f4& x, const f4& y, const f4& z) {
    f4 a, b, c;
    interleave(x, y, z, a, b, c);
    store4(p, a);
    store4(p + 4, b);
    store4(p + 8, c);
}
#if SINEW_HAVE_AVX2
// 8 vertices: the low 128-bit lane holds vertices 0..3 (floats 0..11), the high one 4..7.
SINEW_INLINE void load_xyz(const float* p, f8& x, f8& y, f8& z) {
    deinterleave(join(load4(p), load4(p + 12)), join(load4(p + 4), load4(p + 16)), join(load4(p + 8), load4(p + 20)),
                 x, y, z);
}
SINEW_INLINE f4 low_half(const f8& a) { return __builtin_shufflevector(a, a, 0, 1, 2, 3); }
// Each 128-bit half stored by itself.
SINEW_INLINE void store_xyz(float* p, const f8& x, const f8& y, const f8& z) {
    f8 a, b, c;
    interleave(x, y, z, a, b, c);
    store4(p, low_half(a));
    store4(p + 4, low_half(b));
    store4(p + 8, low_half(c));
    std::memcpy(p + 12, reinterpret_cast<const float*>(&a) + 4, sizeof(f4));  // vextractf128 to memory
    std::memcpy(p + 16, reinterpret_cast<const float*>(&b) + 4, sizeof(f4));
    std::memcpy(p + 20, reinterpret_cast<const float*>(&c) + 4, sizeof(f4));
}
#endif
#if SINEW_HAVE_AVX512
// 16 vertices, in order, one a lane: 48 packed floats as three 16-float vectors, each lane of
// x, y and z picked from them by two two-source permutes (vpermt2ps), and back the same way.
// Element e of vertex v is float 3 v + e: the first permute takes the floats below 32 from
// the first two vectors, the second the rest from the third.
template <int e, std::size_t... v>
SINEW_INLINE f16 packed_element(const f16& a, const f16& b, const f16& c, std::index_sequence<v...>) {
    const f16 ab = __builtin_shufflevector(a, b, (3 * int(v) + e < 32 ? 3 * int(v) + e : 0)...);
    return __builtin_shufflevector(ab, c, (3 * int(v) + e < 32 ? int(v) : 3 * int(v) + e - 16)...);
}
// Floats 16 o .. 16 o + 15 of the packed 48, float f being element f % 3 of vertex f / 3.
template <int o, std::size_t... i>
SINEW_INLINE f16 packed_part(const f16& x, const f16& y, const f16& z, std::index_sequence<i...>) {
    const f16 xy = __builtin_shufflevector(
        x, y, ((16 * o + int(i)) % 3 == 0 ? (16 * o + int(i)) / 3 : (16 * o + int(i)) % 3 == 1 ? 16 + (16 * o + int(i)) / 3 : 0)...);
    return __builtin_shufflevector(xy, z, ((16 * o + int(i)) % 3 == 2 ? 16 + (16 * o + int(i)) / 3 : int(i))...);
}
SINEW_INLINE void load_xyz(const float* p, f16& x, f16& y, f16& z) {
    const f16 a = load16(p), b = load16(p + 16), c = load16(p + 32);
    constexpr auto lanes = std::make_index_sequence<16>();
    x = packed_element<0>(a, b, c, lanes);
    y = packed_element<1>(a, b, c, lanes);
    z = packed_element<2>(a, b, c, lanes);
}
SINEW_INLINE void store_xyz(float* p, const f16& x, const f16& y, const f16& z) {
    constexpr auto lanes = std::make_index_sequence<16>();
    store16(p, packed_part<0>(x, y, z, lanes));
    store16(p + 16, packed_part<1>(x, y, z, lanes));
    store16(p + 32, packed_part<2>(x, y, z, lanes));
}
#endif

// One block's vertex data, packed: 3 floats a position and a normal, read and written in place
// with vector loads and stores. Normals are null when not skinned (no tangents: those take the
// strided path).
struct PackedIo {
    const float* pos;
    const float* nrm;
    float* out_p;
    float* out_n;

    template <class V>
    SINEW_INLINE void load_positions(V& x, V& y, V& z) const {
        load_xyz(pos, x, y, z);
    }
    template <class V>
    SINEW_INLINE void load_normals(V& x, V& y, V& z) const {
        load_xyz(nrm, x, y, z);
    }
    template <class V>
    SINEW_INLINE void store_positions(const V& x, const V& y, const V& z) const {
        store_xyz(out_p, x, y, z);
    }
    template <class V>
    SINEW_INLINE void store_normals(const V& x, const V& y, const V& z) const {
        store_xyz(out_n, x, y, z);
    }
};

// The four rows of the 4x4 transpose of (a, b, c, d), in each 128-bit lane: shufps alone.
SINEW_INLINE void transpose4(f4& a, f4& b, f4& c, f4& d) {
    const f4 ab10 = shufps<1, 0, 1, 0>(a, b), cd10 = shufps<1, 0, 1, 0>(c, d);
    const f4 ab32 = shufps<3, 2, 3, 2>(a, b), cd32 = shufps<3, 2, 3, 2>(c, d);
    a = shufps<1, 3, 1, 3>(ab10, cd10);
    b = shufps<0, 2, 0, 2>(ab10, cd10);
    c = shufps<1, 3, 1, 3>(ab32, cd32);
    d = shufps<0, 2, 0, 2>(ab32, cd32);
}
// 3 floats at p as (x, y, z, 0), and back: an 8-byte and a 4-byte access each, inside the 12
// bytes (the caller's streams may hold anything after them).
SINEW_INLINE f4 load3(const unsigned char* p) {
#if defined(__SSE2__)
    // memcpy, not a cast pointer: a stream's elements need no alignment (still one movsd, one movss).
    double xy;
    float z;
    std::memcpy(&xy, p, sizeof xy);
    std::memcpy(&z, p + 8, sizeof z);
    return f4(_mm_movelh_ps(_mm_castpd_ps(_mm_set_sd(xy)), _mm_set_ss(z)));
#else
    f4 v{};
    std::memcpy(&v, p, 3 * sizeof(float));
    return v;
#endif
}
SINEW_INLINE void store3(unsigned char* p, const f4& v) {
#if defined(__SSE2__)
    _mm_storel_pi(reinterpret_cast<__m64*>(p), v);
    const float z = _mm_cvtss_f32(_mm_movehl_ps(v, v));
    std::memcpy(p + 8, &z, sizeof z);
#else
    std::memcpy(p, &v, 3 * sizeof(float));
#endif
}
SINEW_INLINE f4 group(const f4& v, int) { return v; }
SINEW_INLINE void ungroup(f4& v, const f4& part, int) { v = part; }
#if SINEW_HAVE_AVX2
SINEW_INLINE f4 group(const f8& v, int q) {
    return q == 0 ? __builtin_shufflevector(v, v, 0, 1, 2, 3) : __builtin_shufflevector(v, v, 4, 5, 6, 7);
}
SINEW_INLINE void ungroup(f8& v, const f4& part, int q) {
    const f8 wide = __builtin_shufflevector(part, part, 0, 1, 2, 3, 0, 1, 2, 3);
    v = q == 0 ? wide : __builtin_shufflevector(v, wide, 0, 1, 2, 3, 12, 13, 14, 15);
}
#endif
#if SINEW_HAVE_AVX512
// vextractf32x4 and vinsertf32x4 (GCC lowers the same selections written as shuffles to a
// store and a reload); not always_inline, like where_normal below.
inline SINEW_AVX512 f4 group(const f16& v, int q) {
    return q == 0   ? f4(_mm512_castps512_ps128(v))
           : q == 1 ? f4(_mm512_extractf32x4_ps(v, 1))
           : q == 2 ? f4(_mm512_extractf32x4_ps(v, 2))
                    : f4(_mm512_extractf32x4_ps(v, 3));
}
inline SINEW_AVX512 void ungroup(f16& v, const f4& part, int q) {
    v = q == 0   ? f16(_mm512_castps128_ps512(part))
        : q == 1 ? f16(_mm512_insertf32x4(v, part, 1))
        : q == 2 ? f16(_mm512_insertf32x4(v, part, 2))
                 : f16(_mm512_insertf32x4(v, part, 3));
}
#endif

// Any layout's vertices v .. v + width - 1, gathered into lanes element by element (the last
// vertex repeated past the end of the streams) and scattered back (the repeats dropped): no
// copy through memory, whose narrow stores and wide loads would defeat store forwarding.
struct StridedIo {
    const unsigned char *pos, *nrm, *tan;
    unsigned char *out_p, *out_n, *out_t;
    std::size_t pos_stride, nrm_stride, tan_stride, out_p_stride, out_n_stride, out_t_stride;
    std::size_t rest;  // vertices of the block in the streams, 1 .. width
    unsigned char* spill;  // 16 bytes where the repeated vertices' results go (no branch per store)

    SINEW_INLINE unsigned char* destination(unsigned char* base, std::size_t stride, int k) const {
        return std::size_t(k) < rest ? base + stride * std::size_t(k) : spill;
    }

    // Lanes of vertex 4 q .. 4 q + 3, each the element at base + stride * vertex.
    template <class Load>
    SINEW_INLINE void gather4(const unsigned char* base, std::size_t stride, int q, f4 (&r)[4], Load load) const {
#pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) r[k] = load(base + stride * std::min<std::size_t>(std::size_t(4 * q + k), rest - 1));
    }
    template <class V>
    SINEW_INLINE void gather_xyz(const unsigned char* base, std::size_t stride, V& x, V& y, V& z) const {
#pragma GCC unroll 2
        for (int q = 0; q < int(sizeof(V) / sizeof(f4)); ++q) {
            f4 r[4], gx, gy, gz;
            gather4(base, stride, q, r, load3);
            transpose3(r[0], r[1], r[2], r[3], gx, gy, gz);
            ungroup(x, gx, q);
            ungroup(y, gy, q);
            ungroup(z, gz, q);
        }
    }
    template <class V>
    SINEW_INLINE void scatter_xyz(unsigned char* base, std::size_t stride, const V& x, const V& y, const V& z) const {
#pragma GCC unroll 2
        for (int q = 0; q < int(sizeof(V) / sizeof(f4)); ++q) {
            f4 r[4] = {group(x, q), group(y, q), group(z, q), group(z, q)};
            transpose4(r[0], r[1], r[2], r[3]);
#pragma GCC unroll 4
            for (int k = 0; k < 4; ++k) store3(destination(base, stride, 4 * q + k), r[k]);
        }
    }

    template <class V>
    SINEW_INLINE void load_positions(V& x, V& y, V& z) const {
        gather_xyz(pos, pos_stride, x, y, z);
    }
    template <class V>
    SINEW_INLINE void load_normals(V& x, V& y, V& z) const {
        gather_xyz(nrm, nrm_stride, x, y, z);
    }
    // Tangents are 4 floats (xyz, handedness): whole 16-byte loads and stores.
    template <class V>
    SINEW_INLINE void load_tangents(V& x, V& y, V& z, V& w) const {
#pragma GCC unroll 2
        for (int q = 0; q < int(sizeof(V) / sizeof(f4)); ++q) {
            f4 r[4];
            gather4(tan, tan_stride, q, r, [](const unsigned char* p) { return load4(reinterpret_cast<const float*>(p)); });
            transpose4(r[0], r[1], r[2], r[3]);
            ungroup(x, r[0], q);
            ungroup(y, r[1], q);
            ungroup(z, r[2], q);
            ungroup(w, r[3], q);
        }
    }
    template <class V>
    SINEW_INLINE void store_positions(const V& x, const V& y, const V& z) const {
        scatter_xyz(out_p, out_p_stride, x, y, z);
    }
    template <class V>
    SINEW_INLINE void store_normals(const V& x, const V& y, const V& z) const {
        scatter_xyz(out_n, out_n_stride, x, y, z);
    }
    template <class V>
    SINEW_INLINE void store_tangents(const V& x, const V& y, const V& z, const V& w) const {
#pragma GCC unroll 2
        for (int q = 0; q < int(sizeof(V) / sizeof(f4)); ++q) {
            f4 r[4] = {group(x, q), group(y, q), group(z, q), group(w, q)};
            transpose4(r[0], r[1], r[2], r[3]);
#pragma GCC unroll 4
            for (int k = 0; k < 4; ++k) std::memcpy(destination(out_t, out_t_stride, 4 * q + k), &r[k], sizeof(f4));
        }
    }
};

#if SINEW_HAVE_AVX512
// A 16-vertex block of any layout, an element a lane by AVX-512 gathers and scatters (4 bytes
// each, never past the element), where StridedIo's 128-bit rows would have to be moved into
// 512-bit lanes one at a time: the lanes of a 16-float vector, 32-bit byte offsets k * stride
// (the caller checks that 15 strides fit), the last vertex repeated past the end of the
// streams and the repeats not stored. Not always_inline, like where_normal below.
struct GatherIo16 {
    const StridedIo& io;
    __m512i lanes;      // min(k, rest - 1)
    __mmask16 stored;   // k < rest

    explicit SINEW_AVX512 GatherIo16(const StridedIo& strided)
        : io(strided),
          lanes(_mm512_min_epu32(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
                                 _mm512_set1_epi32(int(strided.rest - 1)))),
          stored(__mmask16((1u << strided.rest) - 1)) {}

    SINEW_AVX512 __m512i offsets(std::size_t stride) const { return _mm512_mullo_epi32(lanes, _mm512_set1_epi32(int(stride))); }
    SINEW_AVX512 void gather(const unsigned char* base, std::size_t stride, f16* out, int n) const {
        const __m512i o = offsets(stride);
        for (int e = 0; e < n; ++e) out[e] = f16(_mm512_i32gather_ps(o, base + 4 * e, 1));
    }
    SINEW_AVX512 void scatter(unsigned char* base, std::size_t stride, const f16* in, int n) const {
        const __m512i o = offsets(stride);
        for (int e = 0; e < n; ++e) _mm512_mask_i32scatter_ps(base + 4 * e, stored, o, in[e], 1);
    }

    inline SINEW_AVX512 void load_positions(f16& x, f16& y, f16& z) const {
        f16 r[3];
        gather(io.pos, io.pos_stride, r, 3);
        x = r[0], y = r[1], z = r[2];
    }
    inline SINEW_AVX512 void load_normals(f16& x, f16& y, f16& z) const {
        f16 r[3];
        gather(io.nrm, io.nrm_stride, r, 3);
        x = r[0], y = r[1], z = r[2];
    }
    inline SINEW_AVX512 void load_tangents(f16& x, f16& y, f16& z, f16& w) const {
        f16 r[4];
        gather(io.tan, io.tan_stride, r, 4);
        x = r[0], y = r[1], z = r[2], w = r[3];
    }
    inline SINEW_AVX512 void store_positions(const f16& x, const f16& y, const f16& z) const {
        const f16 r[3] = {x, y, z};
        scatter(io.out_p, io.out_p_stride, r, 3);
    }
    inline SINEW_AVX512 void store_normals(const f16& x, const f16& y, const f16& z) const {
        const f16 r[3] = {x, y, z};
        scatter(io.out_n, io.out_n_stride, r, 3);
    }
    inline SINEW_AVX512 void store_tangents(const f16& x, const f16& y, const f16& z, const f16& w) const {
        const f16 r[4] = {x, y, z, w};
        scatter(io.out_t, io.out_t_stride, r, 4);
    }
};
#endif

// x where len2 is a normal float, else 0; and x with its sign flipped where d < 0. The
// 16-float versions work with AVX-512's mask registers (GCC splits these vector comparisons
// of 16 floats into one scalar comparison a lane); for len2 >= 0 or NaN, "not normal" is one
// classification (zero, denormal, infinite or NaN).
template <class V>
SINEW_INLINE V where_normal(const V& len2, const V& x) {
    using I = decltype(len2 < len2);
    const I normal = I(len2 >= V{} + FLT_MIN) & I(len2 <= V{} + FLT_MAX);
    return V(normal & I(x));
}
template <class V>
SINEW_INLINE V flip_where_negative(const V& d, const V& x) {
    using I = decltype(d < d);
    return V(I(x) ^ (I(d < V{}) & (I{} + INT32_MIN)));
}
#if SINEW_HAVE_AVX512
// (Not always_inline: the generic callers have no AVX-512 target of their own; GCC inlines
// these into the AVX-512 functions those callers are inlined into.)
inline SINEW_AVX512 f16 where_normal(const f16& len2, const f16& x) {
    return f16(_mm512_maskz_mov_ps(__mmask16(~_mm512_fpclass_ps_mask(len2, 0xBF)), x));
}
inline SINEW_AVX512 f16 flip_where_negative(const f16& d, const f16& x) {
    return f16(_mm512_mask_xor_ps(x, _mm512_cmp_ps_mask(d, _mm512_setzero_ps(), _CMP_LT_OQ), x, _mm512_set1_ps(-0.0f)));
}
#endif

// x * s, where s is 1 / |x| lane by lane, or 0 where |x|^2 = len2 is not a normal float (a
// zero or NaN vector, or one too short or too long to normalise in floats).
template <class V, class Estimate>
SINEW_INLINE V unit_scale(const V& len2, Estimate estimate) {
    return where_normal(len2, rsqrt(len2, estimate));
}

// Position, unit normal and unit tangent from the blended matrices e[row][column], one vertex
// per lane. estimate(x) is the instruction set's estimate of 1 / sqrt(x).
template <bool Normals, bool Tangents, class V, class Io, class Estimate>
SINEW_INLINE void transform_block(const V (&e)[3][4], const Io& io, Estimate estimate) {
    static_assert(Normals || !Tangents);
    V px, py, pz;
    io.load_positions(px, py, pz);
    V nx, ny, nz, tx, ty, tz, tw;
    if constexpr (Normals) io.load_normals(nx, ny, nz);
    if constexpr (Tangents) io.load_tangents(tx, ty, tz, tw);
    const V qx = madd(e[0][0], px, madd(e[0][1], py, madd(e[0][2], pz, e[0][3])));
    const V qy = madd(e[1][0], px, madd(e[1][1], py, madd(e[1][2], pz, e[1][3])));
    const V qz = madd(e[2][0], px, madd(e[2][1], py, madd(e[2][2], pz, e[2][3])));
    if constexpr (Normals) {
        // The normal goes through cofactor(A) = det(A) inverse(A)^T (exact for any scale, where
        // A alone is right only for a uniform one). Its i-th component is the determinant of A
        // with row i replaced by n: with rows a, b, c, (n.(b x c), c.(a x n), -b.(a x n)), and
        // det(A) = a.(b x c): two cross products and four dot products, 24 multiplies.
        const V &ax = e[0][0], &ay = e[0][1], &az = e[0][2];  // row a
        const V &bx = e[1][0], &by = e[1][1], &bz = e[1][2];  // row b
        const V &cx = e[2][0], &cy = e[2][1], &cz = e[2][2];  // row c
        const V ux = msub(by, cz, prod(bz, cy)), uy = msub(bz, cx, prod(bx, cz)), uz = msub(bx, cy, prod(by, cx));  // b x c
        const V vx = msub(ay, nz, prod(az, ny)), vy = msub(az, nx, prod(ax, nz)), vz = msub(ax, ny, prod(ay, nx));  // a x n
        const V rx = madd(nx, ux, madd(ny, uy, prod(nz, uz)));
        const V ry = madd(cx, vx, madd(cy, vy, prod(cz, vz)));
        const V rz = nmadd(bx, vx, nmadd(by, vy, nmadd(bz, vz, V{})));
        const V det = madd(ax, ux, madd(ay, uy, prod(az, uz)));
        const V len2 = madd(rx, rx, madd(ry, ry, prod(rz, rz)));
        // A mirrored blend (det < 0) flips the cofactor's normal: flip it back.
        const V scale = flip_where_negative(det, unit_scale(len2, estimate));
        io.store_normals(rx * scale, ry * scale, rz * scale);
        if constexpr (Tangents) {
            // Like positions (the blended 3x3), normalised. The skinned frame stays
            // orthogonal (n'.t' = n.t), and a mirror turns cross(n', t') against the skinned
            // bitangent: the handedness flips with det's sign.
            const V sx = madd(ax, tx, madd(ay, ty, prod(az, tz)));
            const V sy = madd(bx, tx, madd(by, ty, prod(bz, tz)));
            const V sz = madd(cx, tx, madd(cy, ty, prod(cz, tz)));
            const V tscale = unit_scale(madd(sx, sx, madd(sy, sy, prod(sz, sz))), estimate);
            io.store_tangents(sx * tscale, sy * tscale, sz * tscale, flip_where_negative(det, tw));
        }
    }
    io.store_positions(qx, qy, qz);
}

// Byte offsets min(slot, last) * 64 of a block's width * K slots, two slots a 32-bit lane:
// slot 2j's in even[j], slot 2j + 1's in odd[j]. U is the 32-bit integer vector of the block.
template <class U, int width, int K>
SINEW_INLINE void matrix_offsets(const std::uint16_t* slots, std::uint32_t last, std::uint32_t* even,
                                 std::uint32_t* odd) {
    constexpr int lanes = int(sizeof(U) / 4), pairs = width * K / 2;
    static_assert(pairs % lanes == 0);
    const U limit = U{} + std::int32_t(std::min<std::uint32_t>(last, 0xFFFF) << 6);
    const U field = U{} + std::int32_t(0xFFFF << 6);
#pragma GCC unroll 4
    for (int q = 0; q < pairs / lanes; ++q) {
        U s;
        std::memcpy(&s, slots + 2 * lanes * q, sizeof s);
        U lo = (s << 6) & field, hi = (s >> 10) & field;  // every value below 2^22: signed is fine
        lo = lo < limit ? lo : limit;
        hi = hi < limit ? hi : limit;
        std::memcpy(even + lanes * q, &lo, sizeof lo);
        std::memcpy(odd + lanes * q, &hi, sizeof hi);
    }
}

// The palette matrix of slot j of the block, from matrix_offsets.
SINEW_INLINE const float* matrix(const float* pal, const std::uint32_t* even, const std::uint32_t* odd, int j) {
    // The table picked first: GCC 12's UBSan, instrumenting (j % 2 ? odd : even)[j / 2], read j
    // uninitialised in one arm and took wrong matrices (its -Wuninitialized said so).
    const std::uint32_t* table = j % 2 ? odd : even;
    return reinterpret_cast<const float*>(reinterpret_cast<const unsigned char*>(pal) + table[j / 2]);
}

// p, which the compiler no longer knows the origin of: the offsets just stored are read back
// with plain loads (one each, straight into an address) rather than extracted from the
// vector register they were computed in (two instructions each, one of them a shuffle).
template <class T>
SINEW_INLINE const T* opaque(const T* p) {
    asm("" : "+r"(p));
    return p;
}

// A block reads all of its input before it writes, so in-place skinning works. K influences
// a vertex (4 or 8; fewer are padded with zero weights).
template <int K, bool Normals, bool Tangents, class Io>
SINEW_INLINE void skin_block4(const float* pal, std::uint32_t last, const std::uint16_t* slots, const float* weights,
                              const Io& io) {
    alignas(16) std::uint32_t even_offsets[2 * K], odd_offsets[2 * K];
    matrix_offsets<i4, 4, K>(slots, last, even_offsets, odd_offsets);
    const std::uint32_t *even = opaque(even_offsets), *odd = opaque(odd_offsets);
    f4 blended[4][4];  // [vertex][column]
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) {
        const float* m0 = matrix(pal, even, odd, K * k);
        const f4 w0 = splat(weights[K * k]);
#pragma GCC unroll 4
        for (int c = 0; c < 4; ++c) blended[k][c] = prod(load4(m0 + 4 * c), w0);
#pragma GCC unroll 8
        for (int i = 1; i < K; ++i) {
            const float* m = matrix(pal, even, odd, K * k + i);
            const f4 w = splat(weights[K * k + i]);
#pragma GCC unroll 4
            for (int c = 0; c < 4; ++c) blended[k][c] = madd(load4(m + 4 * c), w, blended[k][c]);
        }
    }
    f4 e[3][4];
#pragma GCC unroll 4
    for (int c = 0; c < 4; ++c)
        transpose3(blended[0][c], blended[1][c], blended[2][c], blended[3][c], e[0][c], e[1][c], e[2][c]);
    transform_block<Normals, Tangents, f4>(e, io, rsqrt_estimate4);
}

#if SINEW_HAVE_AVX2
// The blended matrices e[row][column] of 8 vertices, one a lane; a vertex's blended columns as
// two 8-float vectors, c0|c1 and c2|c3, before the transpose.
template <int K>
SINEW_INLINE SINEW_AVX2 void blend_block8(const float* pal, std::uint32_t last, const std::uint16_t* slots,
                                          const float* weights, f8 (&e)[3][4]) {
    alignas(32) std::uint32_t even_offsets[4 * K], odd_offsets[4 * K];
    matrix_offsets<i8, 8, K>(slots, last, even_offsets, odd_offsets);
    const std::uint32_t *even = opaque(even_offsets), *odd = opaque(odd_offsets);
    // Vertices 0..3, then 4..7: each group transposed as soon as it is blended (a and b), so
    // that its 8 vectors need not all stay live (or spill) while the other group blends.
    f8 t[2][2][3];  // [group][column pair][row]; lanes: column 2 pair | column 2 pair + 1
#pragma GCC unroll 2
    for (int g = 0; g < 2; ++g) {
        f8 blended[2][4];  // [column pair][vertex of the group]
#pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) {
            const int j0 = K * (4 * g + k);
            const float* m0 = matrix(pal, even, odd, j0);
            const f8 w0 = f8(_mm256_set1_ps(weights[j0]));  // a broadcast load, not a shuffle
            f8 lo = prod(load8(m0), w0), hi = prod(load8(m0 + 8), w0);
#pragma GCC unroll 8
            for (int i = 1; i < K; ++i) {
                const float* m = matrix(pal, even, odd, j0 + i);
                const f8 w = f8(_mm256_set1_ps(weights[j0 + i]));
                lo = madd(load8(m), w, lo);
                hi = madd(load8(m + 8), w, hi);
            }
            blended[0][k] = lo;
            blended[1][k] = hi;
        }
#pragma GCC unroll 2
        for (int pair = 0; pair < 2; ++pair) {
            const f8* m = blended[pair];
            transpose3(m[0], m[1], m[2], m[3], t[g][pair][0], t[g][pair][1], t[g][pair][2]);
        }
    }
#pragma GCC unroll 2
    for (int pair = 0; pair < 2; ++pair)
#pragma GCC unroll 3
        for (int row = 0; row < 3; ++row) {
            e[row][2 * pair] = low_lanes(t[0][pair][row], t[1][pair][row]);
            e[row][2 * pair + 1] = high_lanes(t[0][pair][row], t[1][pair][row]);
        }
}

template <bool Normals, bool Tangents, class Io>
SINEW_INLINE SINEW_AVX2 void transform_block8(const f8 (&e)[3][4], const Io& io) {
    transform_block<Normals, Tangents, f8>(e, io, [](const f8& x) SINEW_AVX2 { return f8(_mm256_rsqrt_ps(x)); });
}

template <int K, bool Normals, bool Tangents, class Io>
SINEW_INLINE SINEW_AVX2 void skin_block8(const float* pal, std::uint32_t last, const std::uint16_t* slots,
                                         const float* weights, const Io& io) {
    f8 e[3][4];
    blend_block8<K>(pal, last, slots, weights, e);
    transform_block8<Normals, Tangents>(e, io);
}
#endif

#if SINEW_HAVE_AVX512
// Byte offsets min(slot, last) * 64 of a block's 16 * K slots, in order: 16 at a time widened
// to 32 bits (one instruction), clamped and shifted, and stored 32 bytes at a time (stored 64
// bytes at a time and read back 4 at a time, the block measured 15% slower: store forwarding).
template <int K>
SINEW_INLINE SINEW_AVX512 void matrix_offsets16(const std::uint16_t* slots, std::uint32_t last, std::uint32_t* offsets) {
    const __m512i limit = _mm512_set1_epi32(int(std::min<std::uint32_t>(last, 0xFFFF)));
#pragma GCC unroll 8
    for (int q = 0; q < K; ++q) {
        const __m512i s = _mm512_cvtepu16_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(slots + 16 * q)));
        const __m512i o = _mm512_slli_epi32(_mm512_min_epu32(s, limit), 6);
        _mm256_store_si256(reinterpret_cast<__m256i*>(offsets + 16 * q), _mm512_castsi512_si256(o));
        _mm256_store_si256(reinterpret_cast<__m256i*>(offsets + 16 * q + 8), _mm512_extracti64x4_epi64(o, 1));
    }
}

// The blended matrices e[row][column] of 16 vertices, one a lane. Each vertex's matrix is
// blended whole in one 16-float vector (one multiply a slot: the column-pair halves of the
// 8-vertex block would take two); each group of 4 is transposed within 128-bit lanes
// (shufps, as the other blocks do), which leaves a row of the 4 vertices' columns c in lane
// c, and the 4 groups' rows are then transposed lane by lane (two 2x2 steps of 256- and of
// 128-bit halves). A slot's matrix is a load of its own and its weight the multiply's memory
// operand, broadcast by the multiply ({1to16}): left to itself GCC takes the matrix as that
// operand, which costs a broadcast instruction a slot and, the matrix's address being
// indexed, a second micro-op for the multiply (5% slower in all).
template <int K>
SINEW_INLINE SINEW_AVX512 void blend_block16(const float* pal, const std::uint32_t* offsets, const float* weights,
                                             f16 (&e)[3][4]) {
    // Two offsets a load: one 8-byte load and a shift, where two 4-byte loads measured 3% slower.
    const auto matrix = [&](int j) {
        std::uint64_t pair;
        std::memcpy(&pair, offsets + (j & ~1), sizeof pair);
        const std::uint32_t offset = j % 2 ? std::uint32_t(pair >> 32) : std::uint32_t(pair);
        return reinterpret_cast<const float*>(reinterpret_cast<const unsigned char*>(pal) + offset);
    };
    f16 t[4][3];  // [group][row]; lane 4 c + k: column c of vertex 4 group + k
#pragma GCC unroll 4
    for (int g = 0; g < 4; ++g) {
        f16 blended[4];
#pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) {
            const int j0 = K * (4 * g + k);
            f16 m = prod(in_register(load16(matrix(j0))), f16(_mm512_set1_ps(weights[j0])));
#pragma GCC unroll 8
            for (int i = 1; i < K; ++i)
                m = madd(in_register(load16(matrix(j0 + i))), f16(_mm512_set1_ps(weights[j0 + i])), m);
            blended[k] = m;
        }
        transpose3(blended[0], blended[1], blended[2], blended[3], t[g][0], t[g][1], t[g][2]);
    }
#pragma GCC unroll 3
    for (int row = 0; row < 3; ++row) {
        const f16 &a = t[0][row], &b = t[1][row], &c = t[2][row], &d = t[3][row];
        // 256-bit halves: (a0 a1 b0 b1), (a2 a3 b2 b3), and the same of c, d.
        const f16 ab01 = __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23);
        const f16 ab23 = __builtin_shufflevector(a, b, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31);
        const f16 cd01 = __builtin_shufflevector(c, d, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23);
        const f16 cd23 = __builtin_shufflevector(c, d, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31);
        // 128-bit lanes: (a0 b0 c0 d0) and so on.
        e[row][0] = __builtin_shufflevector(ab01, cd01, 0, 1, 2, 3, 8, 9, 10, 11, 16, 17, 18, 19, 24, 25, 26, 27);
        e[row][1] = __builtin_shufflevector(ab01, cd01, 4, 5, 6, 7, 12, 13, 14, 15, 20, 21, 22, 23, 28, 29, 30, 31);
        e[row][2] = __builtin_shufflevector(ab23, cd23, 0, 1, 2, 3, 8, 9, 10, 11, 16, 17, 18, 19, 24, 25, 26, 27);
        e[row][3] = __builtin_shufflevector(ab23, cd23, 4, 5, 6, 7, 12, 13, 14, 15, 20, 21, 22, 23, 28, 29, 30, 31);
    }
}

template <bool Normals, bool Tangents, class Io>
SINEW_INLINE SINEW_AVX512 void transform_block16(const f16 (&e)[3][4], const Io& io) {
    transform_block<Normals, Tangents, f16>(e, io, [](const f16& x) SINEW_AVX512 { return f16(_mm512_rsqrt14_ps(x)); });
}

template <int K, bool Normals, bool Tangents, class Io>
SINEW_INLINE SINEW_AVX512 void skin_block16(const float* pal, std::uint32_t last, const std::uint16_t* slots,
                                          const float* weights, const Io& io) {
    f16 e[3][4];
    alignas(64) std::uint32_t offsets[16 * K];
    matrix_offsets16<K>(slots, last, offsets);
    blend_block16<K>(pal, opaque(offsets), weights, e);
    transform_block16<Normals, Tangents>(e, io);
}
#endif

// Both layouts, resolved: byte pointers and byte strides.
struct Layout {
    int influences;
    const unsigned char *slots, *weights, *pos, *nrm, *tan;
    unsigned char *out_p, *out_n, *out_t;
    std::size_t slots_stride, weights_stride, pos_stride, nrm_stride, tan_stride, out_p_stride, out_n_stride,
        out_t_stride;
    std::size_t count;
};

Layout layout_of(const SkinningJob& job) {
    Layout l{};
    const SkinningStreams& s = job.streams;
    if (s.positions) {
        const std::size_t k = std::size_t(s.influences);
        auto stride = [](std::size_t given, std::size_t element) { return given ? given : element; };
        l.influences = s.influences;
        l.slots = reinterpret_cast<const unsigned char*>(s.joint_slots);
        l.weights = reinterpret_cast<const unsigned char*>(s.weights);
        l.pos = reinterpret_cast<const unsigned char*>(s.positions);
        l.nrm = reinterpret_cast<const unsigned char*>(s.normals);
        l.tan = s.normals ? reinterpret_cast<const unsigned char*>(s.tangents) : nullptr;
        l.out_p = reinterpret_cast<unsigned char*>(s.out_positions);
        l.out_n = l.nrm ? reinterpret_cast<unsigned char*>(s.out_normals) : nullptr;
        l.out_t = l.tan ? reinterpret_cast<unsigned char*>(s.out_tangents) : nullptr;
        l.slots_stride = stride(s.joint_slots_stride, 2 * k);
        l.weights_stride = stride(s.weights_stride, 4 * k);
        l.pos_stride = stride(s.positions_stride, 12);
        l.nrm_stride = stride(s.normals_stride, 12);
        l.tan_stride = stride(s.tangents_stride, 16);
        l.out_p_stride = stride(s.out_positions_stride, 12);
        l.out_n_stride = stride(s.out_normals_stride, 12);
        l.out_t_stride = stride(s.out_tangents_stride, 16);
        l.count = s.vertex_count;
        return l;
    }
    static_assert(sizeof(glm::u16vec4) == 8 && sizeof(glm::vec4) == 16 && sizeof(glm::vec3) == 12 &&
                  sizeof(glm::mat4) == 64);
    const std::size_t n = job.positions.size();
    const bool with_normals = !job.normals.empty();
    l.influences = 4;
    if (n != 0) {
        l.slots = reinterpret_cast<const unsigned char*>(&job.joint_slots[0].x);
        l.weights = reinterpret_cast<const unsigned char*>(&job.weights[0].x);
        l.pos = reinterpret_cast<const unsigned char*>(&job.positions[0].x);
        l.out_p = reinterpret_cast<unsigned char*>(&job.out_positions[0].x);
        if (with_normals) {
            l.nrm = reinterpret_cast<const unsigned char*>(&job.normals[0].x);
            l.out_n = reinterpret_cast<unsigned char*>(&job.out_normals[0].x);
        }
    }
    l.slots_stride = 8;
    l.weights_stride = 16;
    l.pos_stride = l.nrm_stride = l.out_p_stride = l.out_n_stride = 12;
    l.tan_stride = l.out_t_stride = 16;
    l.count = n;
    return l;
}

struct LinearArgs {
    const float* palette;  // 16 floats a slot
    std::uint32_t last;    // highest slot
    Layout l;
};

// Packed already: the blocks read and write the caller's arrays directly.
bool packed(const Layout& l, int K) {
    return l.influences == K && l.slots_stride == 2 * std::size_t(K) && l.weights_stride == 4 * std::size_t(K) &&
           l.pos_stride == 12 && l.out_p_stride == 12 && (!l.nrm || (l.nrm_stride == 12 && l.out_n_stride == 12)) &&
           !l.tan;
}

// The block of vertices from v of a packed layout (packed() true), read and written in place.
// Each stream's pointer is made opaque, so that it is a register of its own: left to itself GCC
// addresses all four streams from one index register shared by the loop, and an indexed
// address splits a load feeding a permute (and a store) into two micro-ops, where base plus
// displacement keeps one (the AVX-512 block measured 5% faster).
template <bool Normals>
SINEW_INLINE PackedIo packed_io(const Layout& l, std::size_t v) {
    const float* pos = reinterpret_cast<const float*>(l.pos + 12 * v);
    const float* nrm = Normals ? reinterpret_cast<const float*>(l.nrm + 12 * v) : nullptr;
    float* out_p = reinterpret_cast<float*>(l.out_p + 12 * v);
    float* out_n = Normals ? reinterpret_cast<float*>(l.out_n + 12 * v) : nullptr;
    asm("" : "+r"(pos), "+r"(nrm), "+r"(out_p), "+r"(out_n));
    return {pos, nrm, out_p, out_n};
}

// The vertices from v on, `width` at a time through block(slots, weights, io), which skins
// `width` vertices of K influences: the packed layout's last 1 to width - 1 vertices, and
// every vertex of other layouts (strides, other influence counts, tangents), each element
// gathered into lanes and scattered back (StridedIo); influences already K a vertex and packed
// are read in place, others copied into packed arrays (padded with weight-0 copies of the
// first slot). Short blocks repeat their last vertex, so that every vertex gets the same
// arithmetic. (The packed layout's full blocks are the callers' own loop: there the block is
// inlined, which it cannot be through this function for the AVX2 one.)
template <int width, int K, bool Normals, bool Tangents, class Block>
SINEW_INLINE void skin_gathered(const LinearArgs& args, std::size_t v, Block block) {
    const Layout l = args.l;  // a copy: the output stores could alias `args`, not locals
    const std::size_t k_in = std::size_t(l.influences);
    const bool direct = l.influences == K && l.slots_stride == 2 * std::size_t(K) && l.weights_stride == 4 * std::size_t(K);
    std::uint16_t slots[K * width];
    float weights[K * width];
    alignas(16) unsigned char spill[16];
    for (; v < l.count; v += width) {
        const std::size_t rest = std::min<std::size_t>(width, l.count - v);
        const StridedIo io{l.pos + l.pos_stride * v,
                           Normals ? l.nrm + l.nrm_stride * v : nullptr,
                           Tangents ? l.tan + l.tan_stride * v : nullptr,
                           l.out_p + l.out_p_stride * v,
                           Normals ? l.out_n + l.out_n_stride * v : nullptr,
                           Tangents ? l.out_t + l.out_t_stride * v : nullptr,
                           l.pos_stride,
                           l.nrm_stride,
                           l.tan_stride,
                           l.out_p_stride,
                           l.out_n_stride,
                           l.out_t_stride,
                           rest,
                           spill};
        if (direct && rest == std::size_t(width)) {
            block(reinterpret_cast<const std::uint16_t*>(l.slots + 2 * K * v),
                  reinterpret_cast<const float*>(l.weights + 4 * K * v), io);
            continue;
        }
        for (std::size_t k = 0; k < std::size_t(width); ++k) {
            const std::size_t u = v + std::min(k, rest - 1);
            const unsigned char* s = l.slots + l.slots_stride * u;
            const unsigned char* w = l.weights + l.weights_stride * u;
            for (std::size_t i = 0; i < k_in; ++i) {  // fixed-size copies: no memcpy calls
                std::memcpy(slots + K * k + i, s + 2 * i, sizeof(std::uint16_t));
                std::memcpy(weights + K * k + i, w + 4 * i, sizeof(float));
            }
            for (std::size_t i = k_in; i < std::size_t(K); ++i) {  // padding: the first slot, weight 0
                slots[K * k + i] = slots[K * k];
                weights[K * k + i] = 0.0f;
            }
        }
        block(slots, weights, io);
    }
}

// Full packed blocks from the start, then the rest through skin_gathered.
template <int K, bool Normals, bool Tangents>
void skin_linear4(const LinearArgs& a) {
    const Layout l = a.l;  // a copy: the output stores could alias `a`, not locals
    std::size_t v = 0;
    if constexpr (!Tangents)  // (tangents are never packed)
        if (packed(l, K))
            for (; v + 4 <= l.count; v += 4)
                skin_block4<K, Normals, Tangents>(a.palette, a.last, reinterpret_cast<const std::uint16_t*>(l.slots) + K * v,
                                                  reinterpret_cast<const float*>(l.weights) + K * v, packed_io<Normals>(l, v));
    skin_gathered<4, K, Normals, Tangents>(a, v, [&](const std::uint16_t* s, const float* w, const StridedIo& io) {
        skin_block4<K, Normals, Tangents>(a.palette, a.last, s, w, io);
    });
}

#if SINEW_HAVE_AVX2
template <int K, bool Normals, bool Tangents>
SINEW_AVX2 void skin_linear8(const LinearArgs& a) {
    const Layout l = a.l;
    std::size_t v = 0;
    if constexpr (!Tangents)  // (tangents are never packed)
        if (packed(l, K)) {
        // A run of blocks blended, then transformed: two short dependency chains a block
        // rather than one long one, so that more blocks are in flight.
        constexpr std::size_t run = 8;
        f8 e[run][3][4];
        while (v + 8 <= l.count) {
            const std::size_t blocks = std::min(run, (l.count - v) / 8);
            for (std::size_t b = 0; b < blocks; ++b)
                blend_block8<K>(a.palette, a.last, reinterpret_cast<const std::uint16_t*>(l.slots) + K * (v + 8 * b),
                                reinterpret_cast<const float*>(l.weights) + K * (v + 8 * b), e[b]);
            for (std::size_t b = 0; b < blocks; ++b) transform_block8<Normals, Tangents>(e[b], packed_io<Normals>(l, v + 8 * b));
            v += 8 * blocks;
        }
    }
    skin_gathered<8, K, Normals, Tangents>(a, v, [&](const std::uint16_t* s, const float* w, const StridedIo& io) SINEW_AVX2 {
        skin_block8<K, Normals, Tangents>(a.palette, a.last, s, w, io);
    });
}
#endif

#if SINEW_HAVE_AVX512
template <int K, bool Normals, bool Tangents>
SINEW_AVX512 void skin_linear16(const LinearArgs& a) {
    const Layout l = a.l;
    const float* pal = a.palette;  // (locals: the output stores could alias `a`)
    const std::uint32_t last = a.last;
    std::size_t v = 0;
    if constexpr (!Tangents)  // (tangents are never packed)
        if (packed(l, K))
            for (; v + 16 <= l.count; v += 16)
                skin_block16<K, Normals, Tangents>(pal, last, reinterpret_cast<const std::uint16_t*>(l.slots) + K * v,
                                                   reinterpret_cast<const float*>(l.weights) + K * v, packed_io<Normals>(l, v));
    // Gathers and scatters where 15 strides fit their 32-bit offsets.
    constexpr std::size_t widest = std::size_t(INT32_MAX) / 16;
    const bool gathers = l.pos_stride <= widest && l.out_p_stride <= widest && (!Normals || (l.nrm_stride <= widest && l.out_n_stride <= widest)) &&
                         (!Tangents || (l.tan_stride <= widest && l.out_t_stride <= widest));
    skin_gathered<16, K, Normals, Tangents>(a, v, [&](const std::uint16_t* s, const float* w, const StridedIo& io) SINEW_AVX512 {
        if (gathers)
            skin_block16<K, Normals, Tangents>(pal, last, s, w, GatherIo16(io));
        else
            skin_block16<K, Normals, Tangents>(pal, last, s, w, io);
    });
}
#endif

template <int K, bool Normals, bool Tangents>
void skin_linear_dispatch(const LinearArgs& a) {
    switch (active_isa()) {
#if SINEW_HAVE_AVX512
        case Isa::avx512: return skin_linear16<K, Normals, Tangents>(a);
#endif
#if SINEW_HAVE_AVX2
        case Isa::avx2: return skin_linear8<K, Normals, Tangents>(a);
#endif
        default: return skin_linear4<K, Normals, Tangents>(a);
    }
}

template <int K>
void skin_linear_k(const LinearArgs& a) {
    if (a.l.tan)
        skin_linear_dispatch<K, true, true>(a);
    else if (a.l.nrm)
        skin_linear_dispatch<K, true, false>(a);
    else
        skin_linear_dispatch<K, false, false>(a);
}

// A palette matrix not 64-byte aligned straddles two cache lines, and a load across a line
// costs about three (half of the 32-byte loads: std::vector puts a palette at 16 or 48 mod 64).
// So a palette of up to this many slots is copied to aligned stack memory (8 KiB) first where
// it is not aligned and the job has at least 4 vertices a slot to pay for the copy.
constexpr std::size_t copied_palette_slots = 128;

void skin_linear(const SkinningJob& job, const Layout& l) {
    const float* pal = &job.palette[0][0][0];
    const std::size_t slots = job.palette.size();
    alignas(64) float aligned[copied_palette_slots * 16];
    if (reinterpret_cast<std::uintptr_t>(pal) % 64 != 0 && slots <= copied_palette_slots && l.count >= 4 * slots) {
        std::memcpy(aligned, pal, slots * sizeof(glm::mat4));
        pal = aligned;
    }
    const LinearArgs a{pal, std::uint32_t(slots - 1), l};
    // 1 to 4 influences run as 4 (padded with zero weights), 5 to 8 as 8.
    if (l.influences <= 4)
        skin_linear_k<4>(a);
    else
        skin_linear_k<8>(a);
}

// The blend, in the same steps as skinning.glsl's SINEW_SKINNING_DQ path (the reference it is
// checked against): quaternions as (x, y, z, w) vectors, Kavan's closed forms for the motion.
void skin_dual_quaternion(const SkinningJob& job, const Layout& l) {
    const std::uint32_t last = std::uint32_t(job.dual_quaternions.size() - 1);
    const int k_in = l.influences;
    for (std::size_t v = 0; v < l.count; ++v) {
        std::uint16_t s[8];
        float w[8];
        std::memcpy(s, l.slots + l.slots_stride * v, std::size_t(k_in) * sizeof(std::uint16_t));
        std::memcpy(w, l.weights + l.weights_stride * v, std::size_t(k_in) * sizeof(float));
        glm::vec3 p, n, t;
        float handedness = 1.0f;
        std::memcpy(&p, l.pos + l.pos_stride * v, sizeof p);
        if (l.nrm) std::memcpy(&n, l.nrm + l.nrm_stride * v, sizeof n);
        if (l.tan) {
            std::memcpy(&t, l.tan + l.tan_stride * v, sizeof t);
            std::memcpy(&handedness, l.tan + l.tan_stride * v + 12, sizeof handedness);
        }
        const DualQuat& d0 = job.dual_quaternions[std::min<std::uint32_t>(s[0], last)];
        const glm::vec4 first(d0.real.x, d0.real.y, d0.real.z, d0.real.w);
        glm::vec4 real = first * w[0], dual = glm::vec4(d0.dual.x, d0.dual.y, d0.dual.z, d0.dual.w) * w[0];
        glm::vec3 scale = d0.scale * w[0];
        for (int i = 1; i < k_in; ++i) {
            if (w[i] == 0.0f) continue;
            const DualQuat& d = job.dual_quaternions[std::min<std::uint32_t>(s[i], last)];
            const glm::vec4 r(d.real.x, d.real.y, d.real.z, d.real.w);
            // Antipodal quaternions: blend along the short way round.
            const float wi = glm::dot(first, r) < 0.0f ? -w[i] : w[i];
            real += r * wi;
            dual += glm::vec4(d.dual.x, d.dual.y, d.dual.z, d.dual.w) * wi;
            scale += d.scale * w[i];
        }
        float len = glm::length(real);
        if (!(len > 0.0f)) {
            real = glm::vec4(0, 0, 0, 1);
            dual = glm::vec4(0.0f);
            len = 1.0f;
        }
        real /= len;
        dual /= len;
        const glm::vec3 rv(real), dv(dual);
        const auto rotate = [&](const glm::vec3& x) { return x + 2.0f * glm::cross(rv, glm::cross(rv, x) + real.w * x); };
        // The translation 2 (dual * conjugate(real)).xyz, written out.
        const glm::vec3 move = 2.0f * (real.w * dv - dual.w * rv + glm::cross(rv, dv));
        const glm::vec3 out_p = rotate(scale * p) + move;
        std::memcpy(l.out_p + l.out_p_stride * v, &out_p, sizeof out_p);
        // The scale's cofactor turns normals (its inverse transpose, up to length), sign-corrected
        // where it mirrors; a degenerate scale leaves a zero normal.
        const float det = scale.x * scale.y * scale.z;
        const auto unit_or_zero = [](const glm::vec3& x) {
            const float len2 = glm::dot(x, x);
            return len2 > 0.0f ? x / std::sqrt(len2) : glm::vec3(0.0f);
        };
        if (l.nrm) {
            const glm::vec3 c = glm::vec3(scale.y * scale.z, scale.x * scale.z, scale.x * scale.y) * n;
            const glm::vec3 out_n = unit_or_zero(rotate(det < 0.0f ? -c : c));
            std::memcpy(l.out_n + l.out_n_stride * v, &out_n, sizeof out_n);
        }
        if (l.tan) {
            const glm::vec3 out_t = unit_or_zero(rotate(scale * t));
            const float out_w = det < 0.0f ? -handedness : handedness;
            std::memcpy(l.out_t + l.out_t_stride * v, &out_t, sizeof out_t);
            std::memcpy(l.out_t + l.out_t_stride * v + 12, &out_w, sizeof out_w);
        }
    }
}

// The checks run() makes (no slot scan); nullptr when fine.
const char* shape_problem(const SkinningJob& job) {
    const std::size_t slots = job.method == SkinningMethod::linear ? job.palette.size() : job.dual_quaternions.size();
    if (slots == 0)
        return job.method == SkinningMethod::linear ? "SkinningJob: linear skinning needs a palette"
                                                    : "SkinningJob: dual-quaternion skinning needs dual_quaternions";
    const SkinningStreams& s = job.streams;
    if (!s.positions) {
        const std::size_t n = job.positions.size();
        if (job.out_positions.size() < n) return "SkinningJob: out_positions is shorter than positions";
        if (job.joint_slots.size() < n || job.weights.size() < n)
            return "SkinningJob: joint_slots or weights is shorter than positions";
        if (!job.normals.empty() && (job.normals.size() < n || job.out_normals.size() < n))
            return "SkinningJob: normals or out_normals is shorter than positions";
        return nullptr;
    }
    if (s.influences < 1 || s.influences > 8) return "SkinningJob: streams.influences must be 1 to 8";
    const std::size_t k = std::size_t(s.influences);
    auto small = [](std::size_t stride, std::size_t element) { return stride != 0 && stride < element; };
    if (small(s.joint_slots_stride, 2 * k)) return "SkinningJob: joint_slots_stride is smaller than influences slots";
    if (small(s.weights_stride, 4 * k)) return "SkinningJob: weights_stride is smaller than influences weights";
    if (small(s.positions_stride, 12) || small(s.out_positions_stride, 12))
        return "SkinningJob: a positions stride is smaller than 3 floats";
    if (s.normals && (small(s.normals_stride, 12) || small(s.out_normals_stride, 12)))
        return "SkinningJob: a normals stride is smaller than 3 floats";
    if (s.tangents && (small(s.tangents_stride, 16) || small(s.out_tangents_stride, 16)))
        return "SkinningJob: a tangents stride is smaller than 4 floats";
    if (s.vertex_count != 0) {
        if (!s.joint_slots || !s.weights) return "SkinningJob: streams.joint_slots or streams.weights is missing";
        if (!s.out_positions) return "SkinningJob: streams.out_positions is missing";
        if (s.normals && !s.out_normals) return "SkinningJob: streams.out_normals is missing";
        if (s.tangents && !s.normals) return "SkinningJob: tangents need normals";
        if (s.tangents && !s.out_tangents) return "SkinningJob: streams.out_tangents is missing";
    }
    return nullptr;
}

}  // namespace

const char* SkinningJob::problem() const {
    if (const char* p = shape_problem(*this)) return p;
    const std::size_t slots = method == SkinningMethod::linear ? palette.size() : dual_quaternions.size();
    const Layout l = layout_of(*this);
    for (std::size_t v = 0; v < l.count; ++v) {
        std::uint16_t s[8];
        std::memcpy(s, l.slots + l.slots_stride * v, std::size_t(l.influences) * sizeof(std::uint16_t));
        for (int i = 0; i < l.influences; ++i)
            if (s[i] >= slots) return "SkinningJob: a joint slot is outside the palette";
    }
    return nullptr;
}

bool SkinningJob::run() const {
    if (shape_problem(*this)) return false;
    const Layout l = layout_of(*this);
    if (l.count == 0) return true;
    if (method == SkinningMethod::linear)
        skin_linear(*this, l);
    else
        skin_dual_quaternion(*this, l);
    return true;
}

}  // namespace sinew::animation
