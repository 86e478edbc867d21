#pragma once
// Local pose -> model-space matrices, in one forward pass over the parent-ordered joints.
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/transform.hpp>

#include <span>

namespace sinew::animation {

// models[j] = models[parent(j)] * to_matrix(locals[j]); the root's parent is `root`
// (identity by default: model space is the scene root's space). Matrices are affine.
// No allocation, no throw.
struct LocalToModelJob {
    const Skeleton* skeleton = nullptr;
    std::span<const Transform> locals;   // skeleton->size()
    std::span<glm::mat4> models;         // skeleton->size()
    glm::mat4 root{1.0f};

    bool validate() const;
    bool run() const;
};

}  // namespace sinew::animation
