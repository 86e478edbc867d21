#pragma once
// Simple meshes built in code (GL-free): position, normal and UV per vertex, CCW front faces.
#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace sinew::engine {

struct StaticVertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
};

struct MeshData {
    std::vector<StaticVertex> vertices;
    std::vector<std::uint32_t> indices;
};

MeshData make_cube(float half_extent = 0.5f);             // 24 vertices, UVs 0..1 per face
MeshData make_sphere(float radius, int rings, int segments);
MeshData make_plane(float half_extent, float uv_repeat = 1.0f);  // in XZ, facing +Y
// One rectangle of make_plane(half_extent, uv_repeat) cut into tiles.x by tiles.y: tile.x
// counts from -X, tile.y from +Z (the way the UVs grow), with the plane's own positions and
// UVs, so the tiles side by side draw the plane (a ground whose parts can be culled apart).
MeshData make_plane_tile(float half_extent, float uv_repeat, glm::ivec2 tiles, glm::ivec2 tile);

}  // namespace sinew::engine
