#pragma once
// Everything a file gives: skeleton, clips, skinned meshes, materials. GL-free; the engine
// uploads it, the CPU skinning job poses it.
#include <sinew/animation/clip.hpp>
#include <sinew/animation/skeleton.hpp>

#include <glm/gtc/type_precision.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sinew::animation {

// Every mesh is skinned, uniformly: each vertex has 4 palette slots and 4 weights summing
// to 1. The mesh's palette is its own: slot s is skeleton joint `joints[s]` with inverse bind
// matrix `inverse_bind[s]`, so palette[s] = model(joints[s]) * inverse_bind[s].
//  - A mesh whose file has no bones gets one slot: its node with an identity inverse bind
//    (it is placed by global(node)); a mesh referenced by several nodes appears once per node.
//  - Vertices of a skinned mesh with no weight use a slot for the mesh's node (identity).
//  - A mesh split for a palette limit becomes several SkinnedMesh with their own `joints`.
// Unused influences have weight 0 and slot 0. An import that keeps more than 4 influences
// (import::Options::max_influences) also fills the wide arrays below.
struct SkinnedMesh {
    std::string name;
    std::int32_t node = 0;      // skeleton joint of the node that references the mesh
    std::int32_t material = -1; // index into Model::materials, -1 for none

    std::vector<glm::vec3> positions;   // mesh space (bind pose)
    std::vector<glm::vec3> normals;     // same count as positions
    std::vector<glm::vec2> uvs;         // same count, zero where the file has none
    std::vector<glm::u16vec4> joint_slots;  // per vertex: palette slots (index into `joints`)
    std::vector<glm::vec4> weights;         // per vertex: sum 1, largest first
    std::vector<std::uint32_t> indices;     // triangles, 3 per face

    // Every influence of every vertex, when the mesh has a vertex with more than 4 and the
    // import kept them: `wide_influences` (5..8) slots and weights per vertex, flat, largest
    // first, summing to 1, unused ones 0. joint_slots and weights above then hold each
    // vertex's 4 largest, renormalised: the GPU's layout. Empty (and 0) otherwise.
    int wide_influences = 0;
    std::vector<std::uint16_t> wide_joint_slots;
    std::vector<float> wide_weights;

    std::vector<std::uint16_t> joints;      // palette slot -> skeleton joint (the remap)
    std::vector<glm::mat4> inverse_bind;    // palette slot -> inverse bind matrix

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const { return indices.size() / 3; }
    // Largest number of non-zero weights on one vertex (of the wide arrays when set).
    int max_influences() const;
};

// An image the file carries inside itself. Decoding is the engine's job.
struct EmbeddedTexture {
    std::string name;         // the file's name for it ("*0" style when it has none)
    std::string format;       // compressed: the file's hint, e.g. "png", "jpg"; raw: "rgba8"
    int width = 0;            // raw only; 0 for compressed data
    int height = 0;           // raw only
    std::vector<std::uint8_t> bytes;  // the compressed file bytes, or width*height*4 RGBA8
};

struct Material {
    std::string name;
    glm::vec4 base_color{1.0f};      // linear RGBA factor (glTF base color, else diffuse)
    // The texture path as written in the file, and resolved against the model's folder
    // (absolute). When the written path does not exist, its file name is looked up in the
    // model's folder too. Empty when the material has no base color texture.
    std::string base_color_texture_written;
    std::string base_color_texture;  // resolved path, empty when not found or embedded
    bool base_color_texture_found = false;
    std::int32_t embedded_texture = -1;  // index into Model::textures, -1 when not embedded
};

struct Model {
    std::string source;  // the file it came from
    Skeleton skeleton;
    std::vector<Clip> clips;
    std::vector<SkinnedMesh> meshes;
    std::vector<Material> materials;
    std::vector<EmbeddedTexture> textures;
    // Non-fatal problems found while importing, one line each (e.g. a bone without a node
    // kept at its bind pose, key times that had to be sorted).
    std::vector<std::string> warnings;

    // Index of the clip with that name, or -1.
    std::int32_t find_clip(std::string_view name) const;
    // Largest palette of any mesh (what a uniform array must hold).
    std::size_t max_palette_size() const;
};

}  // namespace sinew::animation
