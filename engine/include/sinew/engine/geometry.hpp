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

}  // namespace sinew::engine
