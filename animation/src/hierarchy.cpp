#include <sinew/animation/hierarchy.hpp>

#include "affine.hpp"

namespace sinew::animation {

bool LocalToModelJob::validate() const {
    if (!skeleton) return false;
    std::size_t n = skeleton->size();
    return locals.size() >= n && models.size() >= n;
}

bool LocalToModelJob::run() const {
    if (!validate()) return false;
    const std::int32_t* parents = skeleton->parents().data();
    const std::size_t n = skeleton->size();
    for (std::size_t j = 0; j < n; ++j) {
        glm::mat4 local = detail::compose(locals[j]);
        std::int32_t p = parents[j];
        models[j] = detail::affine_multiply(p < 0 ? root : models[std::size_t(p)], local);
    }
    return true;
}

}  // namespace sinew::animation
