#pragma once
// Axis-aligned boxes; where linear blend skinning can move a mesh (a conservative box for any
// palette, cheap enough to compute every frame, for culling and shadow footprints); and whether
// a triangle mesh encloses a volume (so a depth pass may cull its back faces).
#include <sinew/animation/palette.hpp>
#include <sinew/animation/skinning.hpp>

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace sinew::animation {

struct SkinnedMesh;

struct Aabb {
    glm::vec3 min{1.0f};
    glm::vec3 max{-1.0f};  // min > max: empty (the default)

    bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
    std::array<glm::vec3, 8> corners() const;  // bit 0 picks max.x, bit 1 max.y, bit 2 max.z
    void add(glm::vec3 p);
    void add(const Aabb& box);
};

// The box holding an affine transform of a box (rows as the GPU palette stores them).
Aabb transform(const AffineRows& m, const Aabb& box);

// Per palette slot, the bind-pose box of the vertices the slot moves (weight > 0); empty for
// a slot no vertex uses.
std::vector<Aabb> slot_bounds(const SkinnedMesh& mesh);

// The model-space box that holds the mesh skinned by `palette` with linear blend skinning (the
// GPU path, SkinningMethod::linear): a skinned vertex is a convex combination of its slots'
// transforms of it, and each of those lies in that slot's transformed box. Conservative for any
// palette, as tight as the slots' boxes allow.
// SkinningMethod::dual_quaternion: `palette` holds the DualQuat rows (to_rows) and a blended
// vertex is no convex combination: it swings out along the screw motion between its joints'
// transforms of it (what keeps a twisted joint's volume). The box of the slots' boxes moved by
// their own DualQuat, grown on every side by half its diagonal: for a vertex of two rigid joints
// the blend lies on the screw's arc of at most 180 degrees between the two transforms, within
// half their distance of the chord, and that distance is at most the diagonal. Loose, and for
// more influences or a blended scale a guard band rather than a proof.
Aabb skinned_bounds(std::span<const Aabb> slots, std::span<const AffineRows> palette,
                    SkinningMethod method = SkinningMethod::linear);

// True when the triangles, with vertices welded by equal position, form closed surfaces wound
// counter-clockwise seen from outside: every edge is run as often one way as the other (closed
// pieces may meet along an edge loop, as capsules at a joint do), and each connected piece
// encloses positive volume. Then each ray from outside meets a front face first, so culling
// back faces leaves a depth map unchanged and halves its rasterizing. Open meshes (capes,
// planes, cut-off sleeves), inside-out ones and indices out of range are false.
bool encloses_volume(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);

}  // namespace sinew::animation
