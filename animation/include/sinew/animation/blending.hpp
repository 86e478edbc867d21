#pragma once
// Mixing poses: weighted blend of N poses with per-joint masks, additive layers, cross-fade.
#include <sinew/animation/transform.hpp>

#include <span>

namespace sinew::animation {

// A pose and how much of it to take. joint_weights, when not empty, is a per-joint mask
// multiplied into `weight` (e.g. 1 on the upper body, 0 on the legs).
struct BlendLayer {
    std::span<const Transform> pose;
    float weight = 1.0f;
    std::span<const float> joint_weights;
};

// An additive layer: the difference between `pose` and `reference` (usually the clip's first
// frame), applied on top of the blended result with `weight` and an optional mask:
//   T += w * (T_pose - T_ref),  R = R * slerp(1, inverse(R_ref) * R_pose, w),
//   S *= mix(1, S_pose / S_ref, w).
struct AdditiveLayer {
    std::span<const Transform> pose;
    std::span<const Transform> reference;
    float weight = 1.0f;
    std::span<const float> joint_weights;
};

// Per joint: the normalised weighted average of the layers (translation and scale averaged,
// rotations summed with signs aligned to the first contributing layer and normalised), then
// the additive layers in order. A joint whose total weight is below `threshold`, or 0, takes
// `rest` instead; a weight that is NaN counts as 0. No allocation, no throw.
struct BlendingJob {
    std::span<const BlendLayer> layers;
    std::span<const AdditiveLayer> additive;
    std::span<const Transform> rest;
    std::span<Transform> output;
    float threshold = 1e-4f;

    bool validate() const;
    bool run() const;
};

// Weight of the incoming pose `elapsed` seconds into a cross-fade lasting `duration`:
// smoothstep from 0 to 1, so both the pose and its rate of change are continuous at the ends.
// duration <= 0 (or NaN) gives 1, a NaN elapsed 0.
float crossfade_weight(float elapsed, float duration);

// Cross-fade: output = blend(from, to) with crossfade_weight(elapsed, duration). Per joint,
// translation and scale lerp, rotation shortest-path nlerp. No allocation, no throw.
struct CrossFadeJob {
    std::span<const Transform> from;
    std::span<const Transform> to;
    float elapsed = 0.0f;
    float duration = 0.0f;
    std::span<Transform> output;

    bool validate() const;
    bool run() const;
};

}  // namespace sinew::animation
