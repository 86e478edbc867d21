#pragma once
// The runtime clip's value decoding (private), shared by the sampler and the builder so the
// builder measures exactly what the sampler will produce.
#include <cmath>
#include <cstdint>

namespace sinew::animation::detail {

inline float dequantize(float min, std::uint32_t q, float step) { return min + float(q) * step; }

// A segment's component at `bits` bits: with the track's min and unit (its extent / 255), the
// segment's min and extent (m, e: 0..255 units) and the key's q (0..2^bits - 1),
//   value = lo + q * step,  lo = min + unit * m,  step = unit * e / (2^bits - 1)
// (0 bits: lo). The sampler's lanes compute lo and step in the same order, so the same bits.
inline constexpr float inverse_top[20] = {0.0f,
                                          1.0f / 1,      1.0f / 3,      1.0f / 7,       1.0f / 15,      1.0f / 31,
                                          1.0f / 63,     1.0f / 127,    1.0f / 255,     1.0f / 511,     1.0f / 1023,
                                          1.0f / 2047,   1.0f / 4095,   1.0f / 8191,    1.0f / 16383,   1.0f / 32767,
                                          1.0f / 65535,  1.0f / 131071, 1.0f / 262143,  1.0f / 524287};
inline void segment_range(float min, float unit, std::uint8_t m, std::uint8_t e, std::uint32_t bits, float& lo, float& step) {
    lo = min + unit * float(m);
    step = unit * float(e) * inverse_top[bits];
}

// x, y, z of a rotation on the w >= 0 hemisphere -> the unit quaternion, as x, y, z, w in q.
inline void rotation_from_xyz(float* q) {
    const float n = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    if (n >= 1.0f) {  // quantization pushed it past the unit sphere: w = 0, renormalised
        const float inv = 1.0f / std::sqrt(n);
        q[0] *= inv, q[1] *= inv, q[2] *= inv, q[3] = 0.0f;
    } else {
        q[3] = std::sqrt(1.0f - n);
    }
}

// A segment's record in CompressedClip::segments(): m x, y, z, code, e x, y, z, and where its
// data starts in its group of 8 segments, in units of a full segment's bytes per bit.
// code = bits | rebuilt << 5.
inline constexpr std::uint32_t bits_mask = 31u;
inline constexpr int rebuilt_shift = 5;

// A segment of a rotation track rebuilds one component (`rebuilt`, the code's top bits): 0 w,
// 1 x, 2 y, 3 z; the three stored are the others in x, y, z, w order. The rebuilt one is
// the segment's largest in magnitude (kept >= 0), so no key of it is near 0, where
// the square root loses precision (w near a half turn).
inline int rebuilt_component(int rebuilt) { return rebuilt == 0 ? 3 : rebuilt - 1; }
// q holds the stored three then the rebuilt one (rotation_from_xyz); this puts them in x, y,
// z, w order.
inline void place_rebuilt(float* q, int code) {
    const int d = rebuilt_component(code);
    const float r = q[3];
    for (int c = 3; c > d; --c) q[c] = q[c - 1];
    q[d] = r;
}

}  // namespace sinew::animation::detail
