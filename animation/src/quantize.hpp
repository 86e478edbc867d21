#pragma once
// The runtime clip's value decoding (private), shared by the sampler and the builder so the
// builder measures exactly what the sampler will produce.
#include <cmath>
#include <cstdint>

namespace sinew::animation::detail {

inline float dequantize(float min, std::uint32_t q, float step) { return min + float(q) * step; }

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

}  // namespace sinew::animation::detail
