#pragma once
// One character's playback state, for the common cases: a clip at a time, a cross-fade
// between two clips, and a masked layer (e.g. "wave" on the upper body over "walk"). It owns
// the sampling contexts and pose buffers, sized once, so update() does not allocate; anything
// fancier composes the jobs (sampling, blending, hierarchy) directly.
#include <sinew/animation/model.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>

#include <span>
#include <vector>

namespace sinew::animation {

struct ClipPlayback {
    int clip = -1;  // index into Model::clips; -1 is the rest pose
    float time = 0.0f;
    Wrap wrap = Wrap::loop;
};

struct AnimatorInput {
    ClipPlayback base;
    // Cross-fade from `base` into `target` (elapsed into a fade of duration seconds).
    ClipPlayback target{};
    float fade_elapsed = 0.0f;
    float fade_duration = 0.0f;
    // A layer over the result, mixed in by a per-joint mask times layer_weight (a mask with one
    // entry per joint; anything else: no layer).
    ClipPlayback layer{};
    std::span<const float> layer_mask;
    float layer_weight = 1.0f;
};

class Animator {
public:
    explicit Animator(const Model& model);

    // Samples, blends and runs local-to-model. Clips out of range read as the rest pose.
    void update(const AnimatorInput& input);
    std::span<const Transform> locals() const { return result_.joints; }
    std::span<const glm::mat4> models() const { return models_; }

private:
    void sample(const ClipPlayback& playback, std::size_t slot, Pose& out);

    const Model* model_;
    std::vector<SamplingContext> contexts_;  // per slot (base, target, layer): bound lazily
    Pose base_, target_, layer_, blended_, result_;
    std::vector<float> layer_mask_, below_mask_;
    std::vector<glm::mat4> models_;
};

}  // namespace sinew::animation
