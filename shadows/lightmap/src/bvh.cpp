#include <sinew/lightmap/bvh.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace sinew::lightmap {

namespace {

constexpr std::uint32_t leaf_size = 4;
constexpr int bins = 12;
constexpr int max_depth = 64;

struct Box {
    glm::vec3 min{std::numeric_limits<float>::infinity()};
    glm::vec3 max{-std::numeric_limits<float>::infinity()};
    void add(glm::vec3 p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    void add(const Box& b) {
        min = glm::min(min, b.min);
        max = glm::max(max, b.max);
    }
    float area() const {
        const glm::vec3 d = max - min;
        if (d.x < 0.0f) return 0.0f;
        return 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
};

Box triangle_box(const Triangle& t) {
    Box b;
    b.add(t.a);
    b.add(t.b);
    b.add(t.c);
    return b;
}

// Slab test against the node box; t_near is where the ray enters it.
bool hits_box(glm::vec3 min, glm::vec3 max, glm::vec3 origin, glm::vec3 inverse, float t_max, float& t_near) {
    const glm::vec3 t0 = (min - origin) * inverse, t1 = (max - origin) * inverse;
    const glm::vec3 lo = glm::min(t0, t1), hi = glm::max(t0, t1);
    // NaN (0 * inf, a ray in a slab's plane) must not reject: fmax/fmin drop it.
    const float enter = std::fmax(std::fmax(lo.x, lo.y), std::fmax(lo.z, 0.0f));
    const float leave = std::fmin(std::fmin(hi.x, hi.y), std::fmin(hi.z, t_max));
    t_near = enter;
    return enter <= leave;
}

// Moller-Trumbore; t in the direction's units, both sides count.
bool hits_triangle(const Triangle& tri, glm::vec3 origin, glm::vec3 direction, float t_max, float& t, bool& back) {
    const glm::vec3 e1 = tri.b - tri.a, e2 = tri.c - tri.a;
    const glm::vec3 p = glm::cross(direction, e2);
    const float det = glm::dot(e1, p);
    if (std::fabs(det) < 1e-20f) return false;
    const float inv = 1.0f / det;
    const glm::vec3 s = origin - tri.a;
    const float u = glm::dot(s, p) * inv;
    if (u < 0.0f || u > 1.0f) return false;
    const glm::vec3 q = glm::cross(s, e1);
    const float v = glm::dot(direction, q) * inv;
    if (v < 0.0f || u + v > 1.0f) return false;
    const float hit = glm::dot(e2, q) * inv;
    if (!(hit > 0.0f && hit < t_max)) return false;
    t = hit;
    back = det < 0.0f;
    return true;
}

}  // namespace

Bvh::Bvh(std::span<const Triangle> triangles) : triangles_(triangles.begin(), triangles.end()) {
    original_.resize(triangles_.size());
    std::vector<glm::vec3> centroids(triangles_.size());
    for (std::size_t i = 0; i < triangles_.size(); ++i) {
        original_[i] = std::uint32_t(i);
        centroids[i] = (triangles_[i].a + triangles_[i].b + triangles_[i].c) / 3.0f;
    }
    if (triangles_.empty()) return;
    nodes_.reserve(2 * triangles_.size());
    build(0, std::uint32_t(triangles_.size()), 1, centroids);
}

std::uint32_t Bvh::build(std::uint32_t first, std::uint32_t count, int depth, std::vector<glm::vec3>& centroids) {
    depth_ = std::max(depth_, depth);
    const std::uint32_t index = std::uint32_t(nodes_.size());
    Box box, centre_box;
    for (std::uint32_t i = first; i < first + count; ++i) {
        box.add(triangle_box(triangles_[i]));
        centre_box.add(centroids[i]);
    }
    nodes_.push_back({box.min, box.max, first, count});
    if (count <= leaf_size || depth >= max_depth) return index;

    // Binned surface-area heuristic over the widest centroid axis.
    const glm::vec3 extent = centre_box.max - centre_box.min;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    if (!(extent[axis] > 0.0f)) return index;  // every centroid in one place: a leaf
    const float scale = float(bins) / extent[axis];
    const auto bin_of = [&](std::uint32_t i) {
        // Clamped as a float: a centroid that is not finite (or overflows) goes to bin 0, not
        // to an int conversion of NaN.
        const float at = (centroids[i][axis] - centre_box.min[axis]) * scale;
        return at >= 0.0f ? int(std::min(at, float(bins - 1))) : 0;
    };
    std::array<Box, bins> bin_box{};
    std::array<std::uint32_t, bins> bin_count{};
    for (std::uint32_t i = first; i < first + count; ++i) {
        const int b = bin_of(i);
        bin_box[std::size_t(b)].add(triangle_box(triangles_[i]));
        ++bin_count[std::size_t(b)];
    }
    std::array<float, bins - 1> left_cost{};
    Box running;
    std::uint32_t running_count = 0;
    for (int b = 0; b < bins - 1; ++b) {
        running.add(bin_box[std::size_t(b)]);
        running_count += bin_count[std::size_t(b)];
        left_cost[std::size_t(b)] = running.area() * float(running_count);
    }
    running = {};
    running_count = 0;
    float best = std::numeric_limits<float>::infinity();
    int split = -1;
    for (int b = bins - 1; b > 0; --b) {
        running.add(bin_box[std::size_t(b)]);
        running_count += bin_count[std::size_t(b)];
        const float cost = left_cost[std::size_t(b - 1)] + running.area() * float(running_count);
        if (running_count < count && cost < best) {
            best = cost;
            split = b;
        }
    }
    if (split < 0 || best >= box.area() * float(count)) return index;  // splitting does not pay

    // Partition [first, first + count) by bin, keeping the three arrays in step.
    std::uint32_t middle = first;
    for (std::uint32_t i = first; i < first + count; ++i)
        if (bin_of(i) < split) {
            std::swap(triangles_[i], triangles_[middle]);
            std::swap(centroids[i], centroids[middle]);
            std::swap(original_[i], original_[middle]);
            ++middle;
        }
    if (middle == first || middle == first + count) return index;
    nodes_[index].count = 0;
    build(first, middle - first, depth + 1, centroids);
    nodes_[index].first = build(middle, first + count - middle, depth + 1, centroids);
    return index;
}

template <class OnHit>
void Bvh::walk(glm::vec3 origin, glm::vec3 direction, const float& t_max, OnHit&& hit) const {
    if (nodes_.empty()) return;
    const glm::vec3 inverse = 1.0f / direction;
    std::array<std::uint32_t, max_depth * 2> stack;
    int top = 0;
    stack[std::size_t(top++)] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[std::size_t(--top)]];
        float t_near;
        if (!hits_box(node.min, node.max, origin, inverse, t_max, t_near)) continue;
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
                float t;
                bool back;
                if (hits_triangle(triangles_[i], origin, direction, t_max, t, back) && hit(i, t, back)) return;
            }
        } else {
            const std::uint32_t self = std::uint32_t(&node - nodes_.data());
            stack[std::size_t(top++)] = node.first;
            stack[std::size_t(top++)] = self + 1;
        }
    }
}

bool Bvh::occluded(glm::vec3 origin, glm::vec3 direction, float t_max) const {
    bool any = false;
    walk(origin, direction, t_max, [&](std::uint32_t, float, bool) { return any = true; });
    return any;
}

std::optional<Hit> Bvh::closest(glm::vec3 origin, glm::vec3 direction, float t_max) const {
    std::optional<Hit> best;
    walk(origin, direction, t_max, [&](std::uint32_t i, float t, bool back) {
        t_max = t;
        best = Hit{t, original_[i], back};
        return false;
    });
    return best;
}

}  // namespace sinew::lightmap
