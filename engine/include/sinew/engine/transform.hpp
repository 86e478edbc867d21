#pragma once
// A transform hierarchy: nodes with a parent and a local translation, rotation and scale.
// Parents are added before their children, so world matrices come out of one pass in order.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <vector>

namespace sinew::engine {

struct Transform {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};

    glm::mat4 matrix() const;  // T * R * S
};

class TransformTree {
public:
    static constexpr int no_parent = -1;

    int add(int parent, const Transform& local = {});  // returns the node's index
    Transform& local(int node) { return locals_[std::size_t(node)]; }
    const Transform& local(int node) const { return locals_[std::size_t(node)]; }
    int parent(int node) const { return parents_[std::size_t(node)]; }
    int size() const { return int(locals_.size()); }

    void update();  // recomputes every world matrix, parents first
    const glm::mat4& world(int node) const { return worlds_[std::size_t(node)]; }

private:
    std::vector<int> parents_;
    std::vector<Transform> locals_;
    std::vector<glm::mat4> worlds_;
};

}  // namespace sinew::engine
