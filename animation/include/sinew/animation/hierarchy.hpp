#pragma once
// Local pose -> model-space matrices, in one forward pass over the parent-ordered joints.
#include <sinew/animation/palette.hpp>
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
// below `from`.
//
// The palette can be fused into the pass: with `inverse_bind` given (one per skeleton joint),
// every joint computed also gets models[j] * inverse_bind[j] written to `palette` (mat4)
// and/or `rows` (the 3x4 AffineRows the GPU takes), from the matrix still in registers. That
// is the palette of a mesh whose slots are the skeleton's joints in order; a mesh with its own
// slot-to-joint table uses PaletteJob. Locals are composed 4 joints at a time (SSE2 on
// x86-64). No allocation, no throw.
struct LocalToModelJob {
    const Skeleton* skeleton = nullptr;
    std::span<const Transform> locals;   // skeleton->size()
    std::span<glm::mat4> models;         // skeleton->size()
    glm::mat4 root{1.0f};
    std::int32_t from = Skeleton::no_parent;                   // no_parent: every joint
    std::int32_t to = std::numeric_limits<std::int32_t>::max(); // last joint recomputed
    std::span<const glm::mat4> inverse_bind{};  // optional: skeleton->size(), for the fused palette
    std::span<glm::mat4> palette{};             // optional with inverse_bind: skeleton->size()
    std::span<AffineRows> rows{};               // optional with inverse_bind: skeleton->size()

    bool validate() const;
    bool run() const;
};

}  // namespace sinew::animation
