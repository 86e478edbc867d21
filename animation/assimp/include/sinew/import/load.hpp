#pragma once
// Assimp -> sinew::animation::Model, following the world-space semantics of DESIGN.md.
#include <sinew/animation/model.hpp>

#include <cstddef>
#include <string>

namespace sinew::import {

enum class MissingBoneNode {
    // Vertices weighted to a bone whose node is not in the hierarchy follow the mesh's node,
    // i.e. they stay at their bind pose relative to the mesh; Model::warnings names the bone.
    bind_pose,
    // Throw sinew::Error naming the bone.
    refuse,
};

struct Options {
    // Most palette slots one mesh may use (the uniform array size of the GPU path), >= 2.
    // Meshes with more bones are split by Assimp's SplitByBoneCount to limit - 1 bones (one
    // slot stays free for the mesh's own node), but never below 12 (one triangle can carry
    // 3 x 4 bones, and Assimp does not stop on such a triangle; 3 x max_influences above 4);
    // a mesh that still needs more than the limit is refused with the numbers.
    std::size_t max_palette_joints = 64;
    // Most influences kept per vertex, 1..8 (Assimp's LimitBoneWeights keeps the largest).
    // Above 4, a mesh with a vertex that has more fills SkinnedMesh's wide arrays for the CPU
    // skinning job (pose_model uses them); its 4-influence arrays, the GPU's, keep each
    // vertex's 4 largest, renormalised.
    int max_influences = 4;
    MissingBoneNode missing_bone_node = MissingBoneNode::bind_pose;
    // Key times that go backwards are sorted (stably) and reported in Model::warnings; set
    // this to refuse such files instead. Equal times are always accepted (a step).
    bool refuse_unsorted_keys = false;
};

// Reads a model file. Throws sinew::Error "import: PATH: what" on anything it cannot use:
// a file Assimp cannot read (with Assimp's message), non-finite keys (naming clip and joint),
// a palette over the limit, a skeleton over Skeleton::max_joints joints.
animation::Model load(const std::string& path, const Options& options = {});

struct Isolation {
    // Wall-clock limit for the whole import; the child is killed past it (a limit past about
    // 95 years is taken as 95 years).
    double seconds = 20.0;
    // Address space the child may add to what the caller's process had mapped at the fork; 0,
    // or 2^40 MiB and more (past any address space), is no limit.
    std::size_t memory_mib = 4096;
};

// load() in a child process, for files nobody vouches for (user content, downloads): a crash,
// a hang or an out-of-memory inside Assimp becomes one sinew::Error, e.g.
//   "import: PATH: the importer crashed (signal 11)"
//   "import: PATH: the importer ran past 20 s"
//   "import: PATH: the importer ran out of memory (limit 4096 MiB)"
//   "import: PATH: the importer crashed (exit status 1 without a reply)"  (e.g. a sanitizer)
// and every error load() would throw is thrown with the same text. The child is fork()ed from
// the calling thread (POSIX), runs only the import and sends the Model back as
// animation::to_bytes, which is checked on arrival. Costs a fork and a copy of the model (see
// tests/bench/bench_import.cpp).
animation::Model load_isolated(const std::string& path, const Options& options = {},
                               const Isolation& isolation = {});

}  // namespace sinew::import
