#pragma once
// One character's playback state, for the common cases: a clip at a time, a cross-fade
// between two clips, and a masked layer (e.g. "wave" on the upper body over "walk"). It owns
// the sampling contexts and pose buffers, sized once, so update() does not allocate; anything
// fancier composes the jobs (sampling, blending, hierarchy) directly.
#include <sinew/animation/compressed_clip.hpp>
#include <sinew/animation/model.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/root_motion.hpp>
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
    // `motions`: the root motion of each clip, in Model::clips order (shorter: the clips past
    // its end have none; a default MotionTrack: none), kept alive by the caller like the model.
    // More tracks than clips throws sinew::Error.
    // `runtime`: the clips to sample instead of Model::clips (compress_clip of each, in the same
    // order, kept alive by the caller); empty samples Model::clips. Another count throws.
    explicit Animator(const Model& model, std::span<const MotionTrack> motions = {},
                      std::span<const CompressedClip> runtime = {});

    // Samples, blends and runs local-to-model. Clips out of range read as the rest pose.
    void update(const AnimatorInput& input);

    // The root motion from `from` to `to` (say the last frame's input and this one's), blended
    // the way update(to) blends the pose: each clip playing in `to` moves by its track from the
    // time it had in `from` (in any slot: a fade that ends moves its target into the base) to
    // its time in `to`, weighted as in `to` (cross-fade 1 - w and w; a layer its mask at the
    // track's joint times layer_weight, the rest 1 minus that), the clips without motion
    // counting as standing still. A clip not playing in `from` has not moved yet. Times are
    // playback times: growing across loops (the wrap adds each loop's travel), smaller for a
    // clip played backward. No allocation, no throw.
    Motion root_motion(const AnimatorInput& from, const AnimatorInput& to) const;
    std::span<const Transform> locals() const { return result_.joints; }
    std::span<const glm::mat4> models() const { return models_; }

private:
    void sample(const ClipPlayback& playback, std::size_t slot, Pose& out);

    const Model* model_;
    std::span<const MotionTrack> motions_;
    std::span<const CompressedClip> runtime_;
    std::vector<SamplingContext> contexts_;  // per slot (base, target, layer): bound lazily
    Pose base_, target_, layer_, blended_, result_;
    std::vector<float> layer_mask_, below_mask_;
    std::vector<glm::mat4> models_;
};

}  // namespace sinew::animation
