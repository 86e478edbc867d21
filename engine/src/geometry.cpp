#include <sinew/engine/geometry.hpp>

#include <glm/gtc/constants.hpp>

namespace sinew::engine {

MeshData make_cube(float h) {
    MeshData m;
    // Each face: its normal and two axes spanning it, chosen so (u x v) = normal (CCW from outside).
    const glm::vec3 faces[6][3] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},   {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    for (const auto& f : faces) {
        const auto base = std::uint32_t(m.vertices.size());
        const glm::vec2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (const auto& c : corners) {
            const glm::vec3 p = f[0] * h + f[1] * (c.x * 2 - 1) * h + f[2] * (c.y * 2 - 1) * h;
            m.vertices.push_back({p, f[0], {c.x, 1.0f - c.y}});
        }
        for (auto i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }
    return m;
}

MeshData make_sphere(float radius, int rings, int segments) {
    MeshData m;
    for (int r = 0; r <= rings; ++r) {
        const float v = float(r) / float(rings);
        const float theta = v * glm::pi<float>();
        for (int s = 0; s <= segments; ++s) {
            const float u = float(s) / float(segments);
            const float phi = u * glm::two_pi<float>();
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            m.vertices.push_back({n * radius, n, {u, v}});
        }
    }
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const auto a = std::uint32_t(r * (segments + 1) + s), b = a + std::uint32_t(segments + 1);
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    }
    return m;
}

MeshData make_plane(float h, float uv_repeat) { return make_plane_tile(h, uv_repeat, {1, 1}, {0, 0}); }

MeshData make_plane_tile(float h, float uv_repeat, glm::ivec2 tiles, glm::ivec2 tile) {
    // Fractions across the plane: the same expression on both sides of a shared edge, so
    // neighbouring tiles meet exactly.
    const float u0 = float(tile.x) / float(tiles.x), u1 = float(tile.x + 1) / float(tiles.x);
    const float v0 = float(tile.y) / float(tiles.y), v1 = float(tile.y + 1) / float(tiles.y);
    const auto vertex = [&](float u, float v) {
        return StaticVertex{{-h + 2.0f * h * u, 0.0f, h - 2.0f * h * v}, {0, 1, 0}, {uv_repeat * u, uv_repeat * v}};
    };
    MeshData m;
    m.vertices = {vertex(u0, v0), vertex(u1, v0), vertex(u1, v1), vertex(u0, v1)};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

}  // namespace sinew::engine
