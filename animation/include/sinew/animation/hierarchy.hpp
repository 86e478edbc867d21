#pragma once
// Local pose -> model-space matrices, in one forward pass over the parent-ordered joints.
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/transform.hpp>

#include <cstdint>
#include <limits>
#include <span>

namespace sinew::animation {

// models[j] = models[parent(j)] * to_matrix(locals[j]); the root's parent is `root`
// (identity by default: model space is the scene root's space). Matrices are affine.
//
// By default every joint is computed. With `from` set to a joint, only that joint and its
// descendants with an index up to `to` are recomputed (what an IK pass touched); the other
// entries of `models` are read as they are (parents of `from`) or left alone, so they must
// hold this pose's matrices already. Finding descendants walks up each candidate's parents
// until an index at or below `from`, so the cost is the joints in (from, to] times their depth
// below `from`. No allocation, no throw.
struct LocalToModelJob {
    const Skeleton* skeleton = nullptr;
    std::span<const Transform> locals;   // skeleton->size()
    std::span<glm::mat4> models;         // skeleton->size()
    glm::mat4 root{1.0f};
    std::int32_t from = Skeleton::no_parent;                   // no_parent: every joint
    std::int32_t to = std::numeric_limits<std::int32_t>::max(); // last joint recomputed

    bool validate() const;
    bool run() const;
};

}  // namespace sinew::animation
