#pragma once
// A bounding-volume hierarchy over triangles for the baker's rays: binned-SAH build, a flat
// node array, Moller-Trumbore triangle tests. Written here rather than taken from a library:
// Debian 12's libembree-dev (3.13.5) is built for x86 only and brings TBB, too much weight and a
// portability limit for a GL-free target, for what is a few hundred lines.
#include <glm/glm.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace sinew::lightmap {

struct Triangle {
    glm::vec3 a, b, c;
};

struct Hit {
    float t = 0.0f;              // distance along the (unit) direction
    std::uint32_t triangle = 0;  // index into the triangles the BVH was built from
    bool back_face = false;      // the ray met the triangle's back (clockwise) side
};

class Bvh {
public:
    Bvh() = default;
    explicit Bvh(std::span<const Triangle> triangles);

    // Anything in (0, t_max) along origin + t * direction? direction need not be unit length;
    // t is in its units.
    bool occluded(glm::vec3 origin, glm::vec3 direction, float t_max) const;
    // The nearest hit in (0, t_max).
    std::optional<Hit> closest(glm::vec3 origin, glm::vec3 direction,
                               float t_max = std::numeric_limits<float>::infinity()) const;

    std::size_t triangle_count() const { return triangles_.size(); }
    std::size_t node_count() const { return nodes_.size(); }
    int depth() const { return depth_; }

private:
    struct Node {
        glm::vec3 min, max;
        std::uint32_t first;  // leaf: first triangle; inner: the right child (left is next)
        std::uint32_t count;  // triangles in a leaf, 0 for an inner node
    };
    std::uint32_t build(std::uint32_t first, std::uint32_t count, int depth,
                        std::vector<glm::vec3>& centroids);
    // Calls hit(i, t, back) for each triangle i the ray hits in (0, t_max), in no set order;
    // hit returns true to stop. t_max may shrink inside hit (closest), pruning what follows.
    template <class OnHit>
    void walk(glm::vec3 origin, glm::vec3 direction, const float& t_max, OnHit&& hit) const;

    std::vector<Node> nodes_;
    std::vector<Triangle> triangles_;      // reordered for the leaves
    std::vector<std::uint32_t> original_;  // leaf order -> input index
    int depth_ = 0;
};

}  // namespace sinew::lightmap
