#pragma once
#include <cstdint>

namespace sinew::animation {

enum class Interpolation : std::uint8_t {
    step,    // value of the last key at or before t
    linear,  // lerp for vectors, shortest-path slerp for rotations
    cubic,   // glTF CUBICSPLINE: Hermite with per-key in/out tangents (values are per second)
};

}  // namespace sinew::animation
