#include <sinew/animation/model.hpp>

#include <algorithm>

namespace sinew::animation {

int SkinnedMesh::max_influences() const {
    int most = 0;
    if (wide_influences > 0) {
        const std::size_t k = std::size_t(wide_influences);
        for (std::size_t v = 0; v + k <= wide_weights.size(); v += k)
            most = std::max(most, int(std::count_if(wide_weights.begin() + std::ptrdiff_t(v),
                                                    wide_weights.begin() + std::ptrdiff_t(v + k),
                                                    [](float w) { return w > 0.0f; })));
        return most;
    }
    for (const glm::vec4& w : weights) {
        int n = int(w.x > 0.0f) + int(w.y > 0.0f) + int(w.z > 0.0f) + int(w.w > 0.0f);
        most = std::max(most, n);
    }
    return most;
}

std::int32_t Model::find_clip(std::string_view name) const {
    for (std::size_t i = 0; i < clips.size(); ++i)
        if (clips[i].name() == name) return std::int32_t(i);
    return -1;
}

std::size_t Model::max_palette_size() const {
    std::size_t most = 0;
    for (const SkinnedMesh& m : meshes) most = std::max(most, m.joints.size());
    return most;
}

}  // namespace sinew::animation
