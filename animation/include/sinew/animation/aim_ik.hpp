#pragma once
// Aim IK: turns a joint so that a forward axis points at a target (a head looking, a gun
// aiming), and the same down a chain (spine, neck, head) with a weight per joint.
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/transform.hpp>

#include <cstdint>
#include <span>

namespace sinew::animation {

// The joint turns about its own position so that the ray from `offset` along `forward` (both
// in the joint's local space: the eyes and where they look) passes through `target` (model
// space), then about the line to the target so that `up` (local) leans towards `pole` (a
// model-space direction), then by `twist` radians about that line. With an offset the ray
// cannot reach targets closer to the joint than the offset's distance from the forward line:
// it turns as near as it can and `reached` is false. `weight` in [0, 1] scales the turn
// (slerp from none). Output: a local-space correction (apply_correction). Degenerate input
// stays defined: a target on the joint turns nothing, an up or pole along the aim line skips
// the up step. Assumes uniform scale. No allocation, no throw.
struct AimIKJob {
    glm::mat4 joint{1.0f};  // the joint's model matrix
    glm::vec3 target{0.0f};
    glm::vec3 forward{0.0f, 0.0f, 1.0f};
    glm::vec3 offset{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    glm::vec3 pole{0.0f, 1.0f, 0.0f};
    float twist = 0.0f;
    float weight = 1.0f;
    glm::quat* correction = nullptr;
    bool* reached = nullptr;  // optional: the ray passes within 1e-4 rad of the target

    // Zero or non-finite axes or pole, non-finite target, offset, twist, weight outside [0, 1],
    // no output.
    const char* problem() const;
    bool validate() const { return problem() == nullptr; }
    bool run() const;
};

// An aim down a chain: joints[0] (e.g. the spine) to joints.back() (the head), each an ancestor
// of the next. `forward`, `offset` and `up` are in the last joint's local space. In order, each
// joint turns weights[i] of the way that would make the last joint's ray reach the target, and
// the joints after it are recomputed (local-to-model from it to the last joint); a last weight of
// 1 makes the aim exact. `locals` get the corrections; `models` are updated for the first
// joint's whole subtree. No allocation, no throw.
struct AimChainJob {
    const Skeleton* skeleton = nullptr;
    std::span<const std::int32_t> joints;
    std::span<const float> weights;  // per chain joint, each in [0, 1]
    glm::vec3 target{0.0f};
    glm::vec3 forward{0.0f, 0.0f, 1.0f};
    glm::vec3 offset{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    glm::vec3 pole{0.0f, 1.0f, 0.0f};
    float twist = 0.0f;
    std::span<Transform> locals;  // per skeleton joint, in and out
    std::span<glm::mat4> models;  // per skeleton joint, in (this pose) and out
    bool* reached = nullptr;      // optional: the last joint's aim reached the target

    const char* problem() const;
    bool validate() const { return problem() == nullptr; }
    bool run() const;
};

}  // namespace sinew::animation
