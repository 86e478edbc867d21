#pragma once
// The joint hierarchy: names, parents in topological order, rest pose, inverse bind matrices.
#include <sinew/animation/transform.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sinew::animation {

// Joints are indexed 0..size()-1 and every parent comes before its children, so one forward
// pass computes model matrices. Joint 0 is the root (the file's scene root for imported models).
class Skeleton {
public:
    static constexpr std::int32_t no_parent = -1;
    // Joint indices are stored as 16 bits in meshes.
    static constexpr std::size_t max_joints = 65535;

    Skeleton() = default;

    // Throws sinew::Error when a parent does not come before its child or sizes differ.
    // inverse_bind may be empty (all identity). Names may repeat (files do); find() returns
    // the first.
    Skeleton(std::vector<std::string> names, std::vector<std::int32_t> parents,
             std::vector<Transform> rest, std::vector<glm::mat4> inverse_bind = {});

    std::size_t size() const { return names_.size(); }
    bool empty() const { return names_.empty(); }

    std::span<const std::string> names() const { return names_; }
    std::span<const std::int32_t> parents() const { return parents_; }
    // The rest (bind-time) local transform of every joint; a clip's missing tracks use it.
    std::span<const Transform> rest() const { return rest_; }
    // Inverse bind matrix per joint: model space -> joint space at bind time. Identity for
    // joints that are not bones of any mesh. Meshes carry their own copy per palette slot
    // (SkinnedMesh::inverse_bind), which is what skinning uses.
    std::span<const glm::mat4> inverse_bind() const { return inverse_bind_; }

    const std::string& name(std::size_t joint) const { return names_[joint]; }
    std::int32_t parent(std::size_t joint) const { return parents_[joint]; }

    // Index of the first joint with that name, or -1.
    std::int32_t find(std::string_view name) const;

    // Depth of each joint below the root (root = 0), handy for printing trees.
    std::vector<int> depths() const;

private:
    std::vector<std::string> names_;
    std::vector<std::int32_t> parents_;
    std::vector<Transform> rest_;
    std::vector<glm::mat4> inverse_bind_;
};

}  // namespace sinew::animation
