#include <sinew/animation/bounds.hpp>
#include <sinew/animation/model.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace sinew::animation {

std::array<glm::vec3, 8> Aabb::corners() const {
    return {glm::vec3(min.x, min.y, min.z), glm::vec3(max.x, min.y, min.z), glm::vec3(min.x, max.y, min.z),
            glm::vec3(max.x, max.y, min.z), glm::vec3(min.x, min.y, max.z), glm::vec3(max.x, min.y, max.z),
            glm::vec3(min.x, max.y, max.z), glm::vec3(max.x, max.y, max.z)};
}

void Aabb::add(glm::vec3 p) {
    if (empty()) {
        min = max = p;
        return;
    }
    min = glm::min(min, p);
    max = glm::max(max, p);
}

void Aabb::add(const Aabb& box) {
    if (box.empty()) return;
    add(box.min);
    add(box.max);
}

Aabb transform(const AffineRows& m, const Aabb& box) {
    if (box.empty()) return {};
    // Centre and half extents: each output axis's extent is the sum of |row| times the input's.
    const glm::vec3 c = (box.min + box.max) * 0.5f, e = (box.max - box.min) * 0.5f;
    glm::vec3 center, extent;
    for (int r = 0; r < 3; ++r) {
        const glm::vec4& row = m.rows[r];
        center[r] = row.x * c.x + row.y * c.y + row.z * c.z + row.w;
        extent[r] = std::abs(row.x) * e.x + std::abs(row.y) * e.y + std::abs(row.z) * e.z;
    }
    return {center - extent, center + extent};
}

std::vector<Aabb> slot_bounds(const SkinnedMesh& mesh) {
    std::vector<Aabb> slots(mesh.joints.size());
    const std::size_t n = std::min({mesh.positions.size(), mesh.joint_slots.size(), mesh.weights.size()});
    for (std::size_t v = 0; v < n; ++v)
        for (int k = 0; k < 4; ++k) {
            const std::size_t slot = mesh.joint_slots[v][k];
            if (mesh.weights[v][k] > 0.0f && slot < slots.size()) slots[slot].add(mesh.positions[v]);
        }
    // A vertex with more influences moves with all of them (CPU skinning of the wide arrays).
    const std::size_t k = std::size_t(std::max(mesh.wide_influences, 0));
    for (std::size_t i = 0; k && i < std::min(mesh.wide_weights.size(), mesh.wide_joint_slots.size()); ++i) {
        const std::size_t slot = mesh.wide_joint_slots[i];
        if (mesh.wide_weights[i] > 0.0f && slot < slots.size() && i / k < mesh.positions.size()) slots[slot].add(mesh.positions[i / k]);
    }
    return slots;
}

Aabb skinned_bounds(std::span<const Aabb> slots, std::span<const AffineRows> palette, SkinningMethod method) {
    Aabb box;
    const std::size_t n = std::min(slots.size(), palette.size());
    if (method == SkinningMethod::linear) {
        for (std::size_t s = 0; s < n; ++s) box.add(transform(palette[s], slots[s]));
        return box;
    }
    for (std::size_t s = 0; s < n; ++s)
        if (!slots[s].empty()) box.add(transform(to_rows(to_matrix(dual_quat_from_rows(palette[s]))), slots[s]));
    if (box.empty()) return box;
    const glm::vec3 grow(0.5f * glm::length(box.max - box.min));
    return {box.min - grow, box.max + grow};
}

bool encloses_volume(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
    if (indices.empty() || indices.size() % 3 != 0) return false;
    // Weld: one id per distinct position (bitwise; -0 and +0 differ, which at worst calls a
    // closed mesh open).
    struct Key {
        std::uint32_t x, y, z;
        bool operator==(const Key&) const = default;
    };
    struct Hash {
        std::size_t operator()(const Key& k) const {
            return std::size_t(k.x) * 73856093u ^ std::size_t(k.y) * 19349663u ^ std::size_t(k.z) * 83492791u;
        }
    };
    std::unordered_map<Key, std::uint32_t, Hash> ids;
    std::vector<std::uint32_t> welded(positions.size());
    for (std::size_t v = 0; v < positions.size(); ++v) {
        Key k;
        std::memcpy(&k, &positions[v], sizeof k);
        welded[v] = ids.emplace(k, std::uint32_t(ids.size())).first->second;
    }
    // Connected pieces (union-find over the welded vertices), each to enclose positive volume.
    std::vector<std::uint32_t> parent(ids.size());
    for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
    const auto root = [&](std::uint32_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    // Directed edge counts: closed and consistently wound when every edge runs as often one way
    // as the other. That allows closed pieces meeting along an edge loop, as the demo
    // character's capsules do at the joints (non-manifold, still the boundary of a solid).
    std::unordered_map<std::uint64_t, int> edges;
    const auto edge = [](std::uint32_t a, std::uint32_t b) { return std::uint64_t(a) << 32 | b; };
    struct Face {
        std::uint32_t a;
        double volume;
    };
    std::vector<Face> faces;
    for (std::size_t t = 0; t < indices.size(); t += 3) {
        if (indices[t] >= positions.size() || indices[t + 1] >= positions.size() || indices[t + 2] >= positions.size())
            return false;
        const std::uint32_t a = welded[indices[t]], b = welded[indices[t + 1]], c = welded[indices[t + 2]];
        if (a == b || b == c || c == a) continue;  // no area, no edges
        ++edges[edge(a, b)];
        ++edges[edge(b, c)];
        ++edges[edge(c, a)];
        parent[root(b)] = root(a);
        parent[root(c)] = root(a);
        const glm::dvec3 p0(positions[indices[t]]), p1(positions[indices[t + 1]]), p2(positions[indices[t + 2]]);
        faces.push_back({a, glm::dot(p0, glm::cross(p1, p2))});
    }
    if (faces.empty()) return false;
    for (const auto& [e, count] : edges) {
        const auto reverse = edges.find(e << 32 | e >> 32);
        if (reverse == edges.end() || reverse->second != count) return false;
    }
    std::unordered_map<std::uint32_t, double> volumes;
    for (const Face& f : faces) volumes[root(f.a)] += f.volume;
    for (const auto& [piece, volume] : volumes)
        if (!(volume > 0.0)) return false;
    return true;
}

}  // namespace sinew::animation
