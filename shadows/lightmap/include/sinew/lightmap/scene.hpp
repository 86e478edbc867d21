#pragma once
// What a lightmap is baked from: static triangle meshes in world space and the lights.
// Light units: a point light of intensity I gives irradiance I * cos(theta) / r^2 at distance r;
// a directional light gives `irradiance` * cos(theta). Colours are linear RGB.
#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace sinew::lightmap {

struct Mesh {
    std::string name;                    // for error messages
    std::vector<glm::vec3> positions;    // world space
    std::vector<std::uint32_t> indices;  // triangles, counter-clockwise seen from the lit side
    glm::vec3 albedo{0.8f};              // the sample's base colour
    bool receives = true;                // false: it blocks rays but gets no chart in the atlas
};

struct PointLight {
    glm::vec3 position{0.0f};
    glm::vec3 intensity{1.0f};
};

struct DirectionalLight {
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // from the light into the scene
    glm::vec3 irradiance{1.0f};
};

struct Scene {
    std::vector<Mesh> meshes;
    std::vector<PointLight> points;
    std::vector<DirectionalLight> suns;
};

// An axis-aligned box as 12 outward-facing triangles (24 vertices, 4 per face).
Mesh make_box(std::string name, glm::vec3 center, glm::vec3 size);
// A rectangle in XZ at height y facing +Y, from (x0, z0) to (x1, z1), as 2 triangles.
Mesh make_ground(std::string name, float x0, float z0, float x1, float z1, float y = 0.0f);

// The static part of the demo (`sinew render --demo --casters`): the long ground and the six
// boxes at increasing distance, with the sun along the demo light's direction
// -(0.6, 1, 0.8) and a dim warm point light near the character.
Scene demo_scene();

// Throws sinew::Error ("lightmap: mesh 'ground': triangle 3 is degenerate (zero area)") for a
// mesh with no triangles, an index out of range, a non-finite position, a degenerate triangle,
// no mesh that receives, a non-finite light, or a point light inside a closed mesh.
void validate(const Scene& scene);

// FNV-1a over every byte that changes the bake, for caches.
std::uint64_t scene_hash(const Scene& scene);

}  // namespace sinew::lightmap
