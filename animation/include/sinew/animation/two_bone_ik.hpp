#pragma once
// Two-bone IK: turns a start joint (hip, shoulder) and a middle joint (knee, elbow) so that an
// end joint (ankle, wrist) reaches a target.
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/transform.hpp>

#include <cstdint>
#include <span>

namespace sinew::animation {

// Everything in model space except `middle_axis`. The joints need not be direct parents: the
// start must be an ancestor of the middle, the middle of the end.
//  - The middle joint turns about `middle_axis` (its own local space, the knee's hinge) so that
//    the start-to-end distance is the target's distance, clamped to what the bones can span.
//    Of the two turns that do that, it takes the one on the side a positive turn about the axis
//    bends a straight chain to, so a knee never folds backwards.
//  - The start joint then swings the chain onto the line towards the target, and turns it about
//    that line so the middle joint lies on the side `pole` points to (a direction, not a point),
//    then by `twist` radians more.
//  - `soften` in (0, 1]: beyond soften * (sum of the bone lengths) the reach eases towards full
//    extension instead of snapping straight (1: no easing).
//  - `weight` in [0, 1] scales both corrections (slerp from no turn); 0 changes nothing.
// Outputs, in the joints' local spaces: multiply them into the local rotations
// (local.rotation = local.rotation * correction, see apply_correction) and run local-to-model
// from the start joint. `reached`: the end joint lands within 1e-4 of the chain length of the
// target at full weight. Degenerate chains stay defined: a zero-length bone leaves the middle
// joint alone, a target on the start joint leaves the start joint's direction alone, a pole
// along the chain keeps the bend plane the swing gave. Assumes uniform scale on the joints.
// No allocation, no throw.
struct TwoBoneIKJob {
    const Skeleton* skeleton = nullptr;
    std::span<const glm::mat4> models;  // per joint, model space
    std::int32_t start = -1, middle = -1, end = -1;
    glm::vec3 target{0.0f};
    glm::vec3 pole{0.0f, 0.0f, 1.0f};
    glm::vec3 middle_axis{1.0f, 0.0f, 0.0f};
    float twist = 0.0f;
    float soften = 1.0f;
    float weight = 1.0f;
    glm::quat* start_correction = nullptr;
    glm::quat* middle_correction = nullptr;
    bool* reached = nullptr;  // optional

    // What is wrong with the input, or nullptr: joints out of range or not ancestors of one
    // another, a zero or non-finite pole or axis, a non-finite target, twist, soften outside
    // (0, 1], weight outside [0, 1], missing outputs.
    const char* problem() const;
    bool validate() const { return problem() == nullptr; }
    bool run() const;  // false (outputs untouched) when validate() fails
};

// local.rotation = normalize(local.rotation * correction).
void apply_correction(Transform& local, const glm::quat& correction);

// Whether `ancestor` is `joint` or one of its parents.
bool is_ancestor(const Skeleton& skeleton, std::int32_t ancestor, std::int32_t joint);

}  // namespace sinew::animation
