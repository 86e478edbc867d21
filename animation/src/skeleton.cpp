#include <sinew/animation/error.hpp>
#include <sinew/animation/skeleton.hpp>

namespace sinew::animation {

Skeleton::Skeleton(std::vector<std::string> names, std::vector<std::int32_t> parents,
                   std::vector<Transform> rest, std::vector<glm::mat4> inverse_bind)
    : names_(std::move(names)), parents_(std::move(parents)), rest_(std::move(rest)),
      inverse_bind_(std::move(inverse_bind)) {
    if (inverse_bind_.empty()) inverse_bind_.assign(names_.size(), glm::mat4(1.0f));
    if (parents_.size() != names_.size() || rest_.size() != names_.size() ||
        inverse_bind_.size() != names_.size())
        throw Error("Skeleton: " + std::to_string(names_.size()) + " names but " +
                    std::to_string(parents_.size()) + " parents, " + std::to_string(rest_.size()) +
                    " rest transforms, " + std::to_string(inverse_bind_.size()) + " inverse binds");
    if (names_.size() > max_joints)
        throw Error("Skeleton: " + std::to_string(names_.size()) + " joints, at most " +
                    std::to_string(max_joints));
    for (std::size_t j = 0; j < parents_.size(); ++j) {
        std::int32_t p = parents_[j];
        if (p != no_parent && (p < 0 || std::size_t(p) >= j))
            throw Error("Skeleton: joint " + std::to_string(j) + " '" + names_[j] + "' has parent " +
                        std::to_string(p) + ", which does not come before it");
    }
}

std::int32_t Skeleton::find(std::string_view name) const {
    for (std::size_t j = 0; j < names_.size(); ++j)
        if (names_[j] == name) return std::int32_t(j);
    return -1;
}

std::vector<int> Skeleton::depths() const {
    std::vector<int> d(size(), 0);
    for (std::size_t j = 0; j < size(); ++j)
        if (parents_[j] != no_parent) d[j] = d[std::size_t(parents_[j])] + 1;
    return d;
}

}  // namespace sinew::animation
