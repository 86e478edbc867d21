#pragma once
// A whole model posed at one time, for tools and tests (allocates; a game runs the jobs).
#include <sinew/animation/model.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/skinning.hpp>

#include <span>
#include <vector>

namespace sinew::animation {

struct PosedMesh {
    std::vector<glm::vec3> positions;  // world (scene root) space
    std::vector<glm::vec3> normals;
};

// Samples clip `clip` at `seconds` (clip < 0, or a model without clips: the rest pose), runs
// local-to-model, each mesh's palette and the skinning job (over a mesh's wide influences when
// it has them). One PosedMesh per Model::meshes.
// Throws sinew::Error for a clip index out of range.
std::vector<PosedMesh> pose_model(const Model& model, int clip, float seconds,
                                  SkinningMethod method = SkinningMethod::linear, Wrap wrap = Wrap::loop);

// The meshes skinned with given model matrices (one per skeleton joint), e.g. after IK.
// Throws sinew::Error when the count is wrong.
std::vector<PosedMesh> pose_model(const Model& model, std::span<const glm::mat4> models,
                                  SkinningMethod method = SkinningMethod::linear);

}  // namespace sinew::animation
