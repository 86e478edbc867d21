#include <sinew/lightmap/bvh.hpp>
#include <sinew/lightmap/scene.hpp>

#include <sinew/animation/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstring>
#include <string>

namespace sinew::lightmap {

namespace {

std::string text(glm::vec3 v) {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
    return buffer;
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string mesh_name(const Mesh& mesh, std::size_t index) {
    return mesh.name.empty() ? "mesh " + std::to_string(index) : "mesh '" + mesh.name + "'";
}

}  // namespace

Mesh make_box(std::string name, glm::vec3 center, glm::vec3 size) {
    Mesh m;
    m.name = std::move(name);
    const glm::vec3 h = size * 0.5f;
    // Each face: its normal axis and sign; corners counter-clockwise seen from outside.
    for (int axis = 0; axis < 3; ++axis)
        for (const float sign : {1.0f, -1.0f}) {
            glm::vec3 n(0.0f);
            n[axis] = sign;
            const glm::vec3 u = axis == 1 ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
            const glm::vec3 v = glm::cross(n, u);
            const auto base = std::uint32_t(m.positions.size());
            for (const glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
                m.positions.push_back(center + h * (n + c.x * u + c.y * v));
            for (const std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
        }
    return m;
}

Mesh make_ground(std::string name, float x0, float z0, float x1, float z1, float y) {
    Mesh m;
    m.name = std::move(name);
    m.positions = {{x0, y, z0}, {x0, y, z1}, {x1, y, z1}, {x1, y, z0}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

Scene demo_scene() {
    // The layout of samples/viewer/scene.cpp for the demo character (radius about 1, feet on
    // y = 0): the ground 12 wide, from z = 6 back to z = -40, and the boxes (center, size).
    Scene scene;
    Mesh ground = make_ground("ground", -6.0f, -40.0f, 6.0f, 6.0f);
    ground.albedo = glm::vec3(0.55f, 0.58f, 0.52f);
    scene.meshes.push_back(std::move(ground));
    const glm::vec3 boxes[][2] = {{{1.1f, 0.5f, -0.6f}, {0.5f, 1.0f, 0.5f}},   {{-1.6f, 0.8f, -3.0f}, {0.6f, 1.6f, 0.6f}},
                                  {{2.2f, 1.0f, -7.0f}, {1.0f, 2.0f, 1.0f}},   {{-3.0f, 1.5f, -13.0f}, {1.4f, 3.0f, 1.4f}},
                                  {{3.5f, 2.0f, -22.0f}, {2.0f, 4.0f, 2.0f}}, {{-4.5f, 2.5f, -32.0f}, {2.5f, 5.0f, 2.5f}}};
    int n = 0;
    for (const auto& b : boxes) {
        Mesh box = make_box("box " + std::to_string(n++), b[0], b[1]);
        box.albedo = glm::vec3(0.75f, 0.72f, 0.68f);
        scene.meshes.push_back(std::move(box));
    }
    scene.suns.push_back({-glm::normalize(glm::vec3(0.6f, 1.0f, 0.8f)), glm::vec3(0.9f, 0.87f, 0.8f)});
    scene.points.push_back({{-1.5f, 2.0f, 2.0f}, glm::vec3(1.2f, 0.9f, 0.6f)});
    return scene;
}

void validate(const Scene& scene) {
    if (scene.meshes.empty()) throw Error("lightmap: the scene has no meshes");
    std::vector<Triangle> triangles;
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
        const Mesh& mesh = scene.meshes[m];
        const std::string name = mesh_name(mesh, m);
        if (mesh.indices.size() < 3) throw Error("lightmap: " + name + " has no triangles");
        if (mesh.indices.size() % 3 != 0)
            throw Error("lightmap: " + name + ": " + std::to_string(mesh.indices.size()) + " indices are not whole triangles");
        for (std::size_t i = 0; i < mesh.positions.size(); ++i)
            if (!finite(mesh.positions[i])) throw Error("lightmap: " + name + ": vertex " + std::to_string(i) + " is not finite");
        for (const std::uint32_t i : mesh.indices)
            if (i >= mesh.positions.size())
                throw Error("lightmap: " + name + ": index " + std::to_string(i) + " is past its " +
                            std::to_string(mesh.positions.size()) + " vertices");
        for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
            const glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                            c = mesh.positions[mesh.indices[3 * t + 2]];
            // Zero area relative to the edges' own length, so the test does not depend on units.
            const float edges = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
            if (!(glm::length(glm::cross(b - a, c - a)) > 1e-6f * edges * edges))
                throw Error("lightmap: " + name + ": triangle " + std::to_string(t) + " is degenerate (zero area)");
            triangles.push_back({a, b, c});
            lo = glm::min(lo, glm::min(a, glm::min(b, c)));
            hi = glm::max(hi, glm::max(a, glm::max(b, c)));
        }
    }
    if (std::none_of(scene.meshes.begin(), scene.meshes.end(), [](const Mesh& m) { return m.receives; }))
        throw Error("lightmap: no mesh of the scene receives light (every one has receives = false)");
    for (std::size_t i = 0; i < scene.suns.size(); ++i) {
        const auto& s = scene.suns[i];
        if (!finite(s.direction) || !(glm::length(s.direction) > 0.0f))
            throw Error("lightmap: directional light " + std::to_string(i) + ": direction " + text(s.direction) + " is not a direction");
        if (!finite(s.irradiance)) throw Error("lightmap: directional light " + std::to_string(i) + ": irradiance is not finite");
    }
    if (scene.points.empty()) return;
    // A point light is inside a closed mesh when the rays out of it meet some triangle's back
    // first. Fourteen directions (the axes and the diagonals, tilted off the edges of boxes); a
    // quarter may disagree, for a box standing on the ground shares its bottom's plane.
    const Bvh bvh(triangles);
    for (std::size_t i = 0; i < scene.points.size(); ++i) {
        const auto& p = scene.points[i];
        const std::string name = "point light " + std::to_string(i) + " at " + text(p.position);
        if (!finite(p.position)) throw Error("lightmap: point light " + std::to_string(i) + ": position is not finite");
        if (!finite(p.intensity)) throw Error("lightmap: " + name + ": intensity is not finite");
        int enclosed = 0, rays = 0;
        for (int x = -1; x <= 1; ++x)
            for (int y = -1; y <= 1; ++y)
                for (int z = -1; z <= 1; ++z) {
                    const int nonzero = (x != 0) + (y != 0) + (z != 0);
                    if (nonzero != 1 && nonzero != 3) continue;
                    const glm::vec3 d = glm::normalize(glm::vec3(x, y, z) + glm::vec3(0.0123f, 0.0271f, 0.0319f));
                    ++rays;
                    if (const auto hit = bvh.closest(p.position, d); hit && hit->back_face) ++enclosed;
                }
        if (4 * enclosed >= 3 * rays)
            throw Error("lightmap: " + name + " is inside geometry (the rays out of it meet back faces)");
    }
}

std::uint64_t scene_hash(const Scene& scene) {
    std::uint64_t h = 1469598103934665603ull;
    const auto add = [&h](const void* data, std::size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
    };
    for (const auto& m : scene.meshes) {
        add(m.positions.data(), m.positions.size() * sizeof(glm::vec3));
        add(m.indices.data(), m.indices.size() * sizeof(std::uint32_t));
        add(&m.albedo, sizeof m.albedo);
        const std::size_t n = m.positions.size();
        add(&n, sizeof n);
    }
    for (const auto& p : scene.points) add(&p, sizeof p);
    for (const auto& s : scene.suns) add(&s, sizeof s);
    for (const auto& m : scene.meshes) add(&m.receives, sizeof m.receives);
    return h;
}

}  // namespace sinew::lightmap
