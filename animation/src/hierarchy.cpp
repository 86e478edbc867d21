#include <sinew/animation/hierarchy.hpp>

#include "affine.hpp"

#include <algorithm>

namespace sinew::animation {

bool LocalToModelJob::validate() const {
    if (!skeleton) return false;
    std::size_t n = skeleton->size();
    if (from != Skeleton::no_parent && (from < 0 || std::size_t(from) >= n || to < from)) return false;
    return locals.size() >= n && models.size() >= n;
}

bool LocalToModelJob::run() const {
    if (!validate()) return false;
    const std::int32_t* parents = skeleton->parents().data();
    const std::size_t n = skeleton->size();
    if (from == Skeleton::no_parent) {
        for (std::size_t j = 0; j < n; ++j) {
            glm::mat4 local = detail::compose(locals[j]);
            std::int32_t p = parents[j];
            models[j] = detail::affine_multiply(p < 0 ? root : models[std::size_t(p)], local);
        }
        return true;
    }
    const auto first = std::size_t(from);
    const std::size_t last = std::min(n - 1, std::size_t(to));
    {
        std::int32_t p = parents[first];
        models[first] = detail::affine_multiply(p < 0 ? root : models[std::size_t(p)], detail::compose(locals[first]));
    }
    for (std::size_t j = first + 1; j <= last; ++j) {
        // Parents come before children, so an ancestor chain falls below `from` unless it meets it.
        std::int32_t a = parents[j];
        while (a > from) a = parents[std::size_t(a)];
        if (a != from) continue;
        models[j] = detail::affine_multiply(models[std::size_t(parents[j])], detail::compose(locals[j]));
    }
    return true;
}

}  // namespace sinew::animation
