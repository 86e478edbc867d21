#pragma once
// A pose: one local Transform per joint. Jobs take and give spans of Transform, so a Pose is
// only the owner of such a span.
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/transform.hpp>

#include <span>
#include <vector>

namespace sinew::animation {

struct Pose {
    std::vector<Transform> joints;

    Pose() = default;
    explicit Pose(std::size_t joint_count) : joints(joint_count) {}
    explicit Pose(const Skeleton& skeleton) : joints(skeleton.rest().begin(), skeleton.rest().end()) {}

    std::size_t size() const { return joints.size(); }
    operator std::span<Transform>() { return joints; }
    operator std::span<const Transform>() const { return joints; }
};

}  // namespace sinew::animation
