#pragma once
// The GPU's skinned positions and unit normals of one mesh in model space (before the world
// matrix), captured from skinned.vert by transform feedback: what the tests compare with the CPU reference. Test
// tooling: the runtime never compiles this program. It skins by the model's method (linear or
// dual quaternions, SkinnedModel::skinning_defines()).
#include <sinew/engine/shader.hpp>
#include <sinew/engine/skinned_model.hpp>

#include <glm/glm.hpp>

#include <cstddef>
#include <vector>

namespace sinew::tooling {

class SkinningCapture {
public:
    SkinningCapture(const engine::ShaderLibrary& shaders, engine::Api api, const engine::SkinnedModel& model);

    struct Skinned {
        std::vector<glm::vec3> positions, normals;
    };
    // Needs a complete draw framebuffer bound (headless contexts have no default one). Throws
    // sinew::Error when the palettes do not suit the model (SkinnedModel::check).
    Skinned skin(const engine::ModelPalettes& palettes, std::size_t mesh) const;

private:
    const engine::SkinnedModel* model_;
    engine::Program program_;
};

}  // namespace sinew::tooling
