#include "follow_camera.hpp"

#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>

#include <algorithm>
#include <limits>
#include <vector>

namespace sinew::viewer {

FollowCamera::FollowCamera(const animation::Model& model, int clip, std::optional<glm::vec3> position)
    : model_(&model), clip_(clip) {
    if (clip >= 0) {
        const animation::Clip& c = model.clips[std::size_t(clip)];
        for (std::size_t j = 0; j < c.joint_count() && joint_ < 0; ++j) {
            const auto track = c.translation(j);
            for (std::size_t k = 1; k < track.values.size(); ++k)
                if (track.values[k] != track.values[0]) {
                    joint_ = std::int32_t(j);
                    break;
                }
        }
    }
    // The bounds the model sweeps around its own path, where animated_bounds takes the world's.
    samples::Bounds b{glm::vec3(std::numeric_limits<float>::max()), glm::vec3(-std::numeric_limits<float>::max())};
    const float duration = clip >= 0 ? model.clips[std::size_t(clip)].duration() : 0.0f;
    const int samples = duration > 0.0f ? 16 : 1;
    for (int k = 0; k < samples; ++k) {
        const float t = duration * float(k) / float(samples);
        const glm::vec3 moved = travel(t);
        for (const auto& mesh : animation::pose_model(model, clip, t))
            for (const glm::vec3& p : mesh.positions) {
                b.min = glm::min(b.min, p - moved);
                b.max = glm::max(b.max, p - moved);
            }
    }
    if (b.min.x > b.max.x) b.min = b.max = glm::vec3(0.0f);
    base_ = samples::frame_camera(b, position ? std::optional<glm::vec3>(b.center() + *position) : std::nullopt, 1.25f);
}

glm::vec3 FollowCamera::root(float seconds) const {
    if (joint_ < 0) return glm::vec3(0.0f);
    const animation::Skeleton& skeleton = model_->skeleton;
    const animation::Clip& c = model_->clips[std::size_t(clip_)];
    animation::Pose locals(skeleton);
    animation::SamplingContext context(c);
    animation::SamplingJob{&c, seconds, animation::Wrap::clamp, &context, skeleton.rest(), locals}.run();
    std::vector<glm::mat4> models(skeleton.size());
    animation::LocalToModelJob{&skeleton, locals, models}.run();
    return glm::vec3(models[std::size_t(joint_)][3]);
}

glm::vec3 FollowCamera::travel(float seconds) const {
    if (joint_ < 0) return glm::vec3(0.0f);
    glm::vec3 sum(0.0f);
    constexpr int taps = 11;  // one second, centred
    const animation::Clip& c = model_->clips[std::size_t(clip_)];
    // The clip loops: the time wraps first, so the smoothing near either end stays on this lap.
    const float lap = animation::wrap_time(seconds, c.duration(), animation::Wrap::loop);
    for (int k = 0; k < taps; ++k) sum += root(std::clamp(lap + 0.1f * float(k - taps / 2), 0.0f, c.duration()));
    sum /= float(taps);
    return {sum.x, 0.0f, sum.z};
}

engine::Camera FollowCamera::at(float seconds) const {
    engine::Camera camera = base_;
    const glm::vec3 moved = travel(seconds);
    camera.position += moved;
    camera.target += moved;
    return camera;
}

}  // namespace sinew::viewer
