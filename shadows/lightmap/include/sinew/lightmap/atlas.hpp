#pragma once
// Lightmap UVs: the triangles of each mesh grouped into planar charts (one per plane the mesh
// has, the handbook's "polygon"), each chart a rectangle of texels aligned with its plane's
// axes, at `texels_per_unit`, with `gutter` texels of border on every side, shelf-packed into
// one atlas. A chart's face spans exactly its interior texels, so the polygon edge lies on a
// texel boundary and the gutter texels (dilated from the edge) are what bilinear filtering
// reads beyond it.
#include <sinew/lightmap/scene.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace sinew::lightmap {

struct AtlasSettings {
    float texels_per_unit = 8.0f;  // texel density in world units; finite, > 0
    int gutter = 2;                // texels around each chart, 2..64
    int max_size = 8192;           // the atlas side may not exceed this, 1..16384
};

struct Chart {
    std::uint32_t mesh = 0;
    std::vector<std::uint32_t> triangles;  // indices of the mesh's triangles
    glm::vec3 normal{0, 1, 0};             // the plane, outward (the triangles' front side)
    glm::vec3 axis_u{1, 0, 0}, axis_v{0, 0, 1};
    glm::vec2 plane_min{0.0f}, plane_size{0.0f};  // the face's extent along axis_u, axis_v
    float plane_offset = 0.0f;                    // dot(normal, p) for p on the plane
    int x = 0, y = 0;                             // first interior texel in the atlas
    int width = 0, height = 0;                    // interior texels

    // The world point at chart texel coordinates (s, t), 0..width and 0..height.
    glm::vec3 point(float s, float t) const;
    // Chart texel coordinates of a world point on (or projected onto) the plane.
    glm::vec2 texel_coordinates(glm::vec3 p) const;
};

struct Atlas {
    int width = 0, height = 0;  // texels
    AtlasSettings settings;
    std::vector<Chart> charts;
    // Per mesh, one UV per index (3 per triangle), in [0, 1] with v = 0 at the first row
    // (empty, as is triangle_chart, for a mesh that does not receive).
    std::vector<std::vector<glm::vec2>> corner_uvs;
    // Per mesh and triangle, its chart.
    std::vector<std::vector<std::uint32_t>> triangle_chart;
};

// The texel density at which the receiving meshes' triangles cover about `texels` texels (their
// area times the density squared; the charts' rectangles and gutters add to that): a density
// that suits a scene in any units. Validates the scene; `texels` must be finite and > 0.
float texel_density_for(const Scene& scene, double texels);

// Validates the scene and the settings (sinew::Error on bad input: "lightmap: texel density
// 'nan' is not a finite positive number").
Atlas build_atlas(const Scene& scene, const AtlasSettings& settings);

}  // namespace sinew::lightmap
