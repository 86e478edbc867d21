#include <sinew/animation/animator.hpp>
#include <sinew/animation/blending.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/animation/hierarchy.hpp>

#include <algorithm>
#include <string>

namespace sinew::animation {

Animator::Animator(const Model& model, std::span<const MotionTrack> motions, std::span<const CompressedClip> runtime)
    : model_(&model),
      motions_(motions),
      runtime_(runtime),
      base_(model.skeleton),
      target_(model.skeleton),
      layer_(model.skeleton),
      blended_(model.skeleton),
      result_(model.skeleton),
      layer_mask_(model.skeleton.size()),
      below_mask_(model.skeleton.size()),
      models_(model.skeleton.size(), glm::mat4(1.0f)) {
    if (motions.size() > model.clips.size())
        throw Error("animator: " + std::to_string(motions.size()) + " motion tracks for " +
                    std::to_string(model.clips.size()) + " clips");
    if (!runtime.empty() && runtime.size() != model.clips.size())
        throw Error("animator: " + std::to_string(runtime.size()) + " runtime clips for " +
                    std::to_string(model.clips.size()) + " clips");
    for (std::size_t c = 0; c < runtime.size(); ++c)
        if (runtime[c].joint_count() != model.skeleton.size())
            throw Error("animator: runtime clip " + std::to_string(c) + " '" + runtime[c].name() + "' has " +
                        std::to_string(runtime[c].joint_count()) + " joints, the skeleton " +
                        std::to_string(model.skeleton.size()));
    // One context per clip and slot, so switching clips never allocates in update().
    contexts_.resize(model.clips.size() * 3);
    for (std::size_t slot = 0; slot < 3; ++slot)
        for (std::size_t c = 0; c < model.clips.size(); ++c) {
            SamplingContext& context = contexts_[slot * model.clips.size() + c];
            if (runtime.empty())
                context.bind(model.clips[c]);
            else
                context.bind(runtime[c]);
        }
}

void Animator::sample(const ClipPlayback& playback, std::size_t slot, Pose& out) {
    const auto& rest = model_->skeleton.rest();
    if (playback.clip < 0 || std::size_t(playback.clip) >= model_->clips.size()) {
        std::copy(rest.begin(), rest.end(), out.joints.begin());
        return;
    }
    SamplingJob job;
    if (runtime_.empty())
        job.clip = &model_->clips[std::size_t(playback.clip)];
    else
        job.compressed = &runtime_[std::size_t(playback.clip)];
    job.time = playback.time;
    job.wrap = playback.wrap;
    job.context = &contexts_[slot * model_->clips.size() + std::size_t(playback.clip)];
    job.rest = rest;
    job.output = out.joints;
    job.run();
}

void Animator::update(const AnimatorInput& input) {
    sample(input.base, 0, base_);
    if (input.fade_duration > 0.0f && input.target.clip >= 0) {
        sample(input.target, 1, target_);
        CrossFadeJob fade;
        fade.from = base_.joints;
        fade.to = target_.joints;
        fade.elapsed = input.fade_elapsed;
        fade.duration = input.fade_duration;
        fade.output = blended_.joints;
        fade.run();
    } else {
        std::copy(base_.joints.begin(), base_.joints.end(), blended_.joints.begin());
    }
    if (input.layer.clip >= 0 && input.layer_mask.size() == result_.size()) {
        sample(input.layer, 2, layer_);
        // Per joint: mix(pose so far, layer, mask * weight), as two normalised layers.
        for (std::size_t j = 0; j < result_.size(); ++j) {
            layer_mask_[j] = std::clamp(input.layer_mask[j] * input.layer_weight, 0.0f, 1.0f);
            below_mask_[j] = 1.0f - layer_mask_[j];
        }
        const BlendLayer layers[] = {{blended_.joints, 1.0f, below_mask_}, {layer_.joints, 1.0f, layer_mask_}};
        BlendingJob blend;
        blend.layers = layers;
        blend.rest = model_->skeleton.rest();
        blend.output = result_.joints;
        blend.run();
    } else {
        std::copy(blended_.joints.begin(), blended_.joints.end(), result_.joints.begin());
    }
    LocalToModelJob hierarchy;
    hierarchy.skeleton = &model_->skeleton;
    hierarchy.locals = result_.joints;
    hierarchy.models = models_;
    hierarchy.run();
}

Motion Animator::root_motion(const AnimatorInput& from, const AnimatorInput& to) const {
    const bool fading = to.fade_duration > 0.0f && to.target.clip >= 0;
    const bool layered = to.layer.clip >= 0 && to.layer_mask.size() == result_.size();
    // What played in `from`: its inactive slots hold nothing.
    const ClipPlayback none{};
    const bool was_fading = from.fade_duration > 0.0f && from.target.clip >= 0;
    const bool was_layered = from.layer.clip >= 0 && from.layer_mask.size() == result_.size();
    const ClipPlayback* previous[] = {&from.base, was_fading ? &from.target : &none, was_layered ? &from.layer : &none};
    const ClipPlayback* current[] = {&to.base, &to.target, &to.layer};
    const float fade = fading ? crossfade_weight(to.fade_elapsed, to.fade_duration) : 0.0f;
    Motion motions[3];
    float weights[3] = {fading ? 1.0f - fade : 1.0f, fade, 0.0f};
    for (std::size_t slot = 0; slot < 3; ++slot) {
        if ((slot == 1 && !fading) || (slot == 2 && !layered)) continue;
        const ClipPlayback& now = *current[slot];
        const MotionTrack* track = now.clip >= 0 && std::size_t(now.clip) < motions_.size() &&
                                           !motions_[std::size_t(now.clip)].times().empty()
                                       ? &motions_[std::size_t(now.clip)]
                                       : nullptr;
        if (slot == 2) {
            // The layer's share where the motion is taken from; the skeleton's root without one.
            const auto j = std::size_t(track && track->joint() >= 0 ? track->joint() : 0);
            const float layer = j < to.layer_mask.size() ? std::clamp(to.layer_mask[j] * to.layer_weight, 0.0f, 1.0f) : 0.0f;
            weights[0] *= 1.0f - layer;
            weights[1] *= 1.0f - layer;
            weights[2] = layer;
        }
        if (!track) continue;  // stands still, with its weight
        // The same clip in the same slot first, then in any other.
        const ClipPlayback* before = previous[slot]->clip == now.clip ? previous[slot] : nullptr;
        for (std::size_t other = 0; other < 3 && !before; ++other)
            if (previous[other]->clip == now.clip) before = previous[other];
        if (!before || before->clip < 0) continue;
        RootMotionJob{track, double(before->time), double(now.time), now.wrap, &motions[slot]}.run();
    }
    Motion out;
    MotionBlendJob{motions, weights, &out}.run();
    return out;
}

}  // namespace sinew::animation
