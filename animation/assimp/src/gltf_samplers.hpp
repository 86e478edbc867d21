#pragma once
// glTF 2.0 animation samplers read as the file writes them. Assimp 5.2.5 plays STEP keys as
// linear and drops CUBICSPLINE tangents; this reads the JSON and the accessors itself so the
// importer can give the runtime step and cubic tracks. Everything else (nodes, meshes, skins)
// stays with Assimp.
#include <sinew/animation/clip.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace sinew::import::detail {

struct GltfTrack {
    std::size_t node = 0;  // index into the file's "nodes"
    animation::Channel channel = animation::Channel::translation;
    animation::Interpolation interpolation = animation::Interpolation::linear;
    std::vector<float> times;           // seconds, as written (not yet checked for order)
    std::vector<glm::vec3> vectors;     // translation or scale: keys (x3 for cubic: in, value, out)
    std::vector<glm::quat> rotations;   // rotation: keys (x3 for cubic), not normalised
};

struct GltfAnimation {
    std::string name;
    std::vector<GltfTrack> tracks;  // in channel order; "weights" channels are left out
};

struct GltfFile {
    std::vector<GltfAnimation> animations;
    std::vector<std::vector<std::size_t>> children;  // per node, as written
    std::vector<std::size_t> scene_roots;            // the scene Assimp loads ("scene", else 0)
};

// Reads a .gltf or .glb file's node tree and animation samplers. Returns nothing for files
// that are not glTF 2.0 (Assimp's glTF 1 reader keeps them). Throws sinew::Error
// "import: PATH: ..." naming the animation, sampler or accessor for anything out of bounds
// or malformed.
std::optional<GltfFile> read_gltf_animations(const std::string& path);

}  // namespace sinew::import::detail
