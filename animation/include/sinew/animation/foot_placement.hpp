#pragma once
// Feet on uneven ground: each foot raised or lowered by the height of the surface under it,
// the pelvis lowered so every foot can reach, two-bone IK on each leg. The caller queries its
// own world for the heights (ray, height field, boxes); this job only poses.
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/transform.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

namespace sinew::animation {

struct LegChain {
    std::int32_t hip = -1, knee = -1, ankle = -1;
    glm::vec3 knee_axis{1.0f, 0.0f, 0.0f};  // the knee's hinge, in its local space
    float ground = 0.0f;                     // model-space height of the surface under this foot
};

// Model space is +Y up. The clip was authored on flat ground at `reference_ground`; a foot over
// ground h moves by (h - reference_ground) * weight, the pelvis by the smallest of the legs'
// moves (down for a foot over a dip, up when every foot is over a step), then each leg reaches
// its ankle's target with two-bone IK, each knee keeping the side the animation bends it to
// (`pole` for a straight leg). Updates `locals` (pelvis
// translation, hip and knee rotations) and `models` (the pelvis's subtree). At most
// max_legs legs. No allocation, no throw.
struct FootPlacementJob {
    static constexpr std::size_t max_legs = 8;

    const Skeleton* skeleton = nullptr;
    std::int32_t pelvis = -1;  // an ancestor of every hip
    std::span<const LegChain> legs;
    float reference_ground = 0.0f;
    glm::vec3 pole{0.0f, 0.0f, 1.0f};
    float weight = 1.0f;
    std::span<Transform> locals;  // per skeleton joint, in and out
    std::span<glm::mat4> models;  // per skeleton joint, in (this pose) and out
    float* pelvis_offset = nullptr;  // optional: how far the pelvis moved along +Y
    bool* reached = nullptr;         // optional: every ankle reached its target

    const char* problem() const;
    bool validate() const { return problem() == nullptr; }
    bool run() const;
};

}  // namespace sinew::animation
