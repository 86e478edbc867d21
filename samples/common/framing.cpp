#include "framing.hpp"

#include <sinew/animation/model_pose.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace sinew::samples {

int find_clip(const animation::Model& model, const std::string& clip) {
    if (model.clips.empty()) {
        if (!clip.empty()) throw Error("clip '" + clip + "': " + model.source + " has no clips");
        return -1;
    }
    if (clip.empty()) return 0;
    int index = -1;
    auto [end, ec] = std::from_chars(clip.data(), clip.data() + clip.size(), index);
    if (ec == std::errc() && end == clip.data() + clip.size() && index >= 0 && std::size_t(index) < model.clips.size())
        return index;
    const int named = model.find_clip(clip);
    if (named >= 0) return named;
    std::string names;
    for (std::size_t i = 0; i < model.clips.size(); ++i)
        names += (i ? ", " : "") + std::to_string(i) + " '" + model.clips[i].name() + "'";
    throw Error("clip '" + clip + "' not found; the clips are: " + names);
}

Bounds animated_bounds(const animation::Model& model, int clip) {
    Bounds b{glm::vec3(std::numeric_limits<float>::max()), glm::vec3(-std::numeric_limits<float>::max())};
    const float duration = clip >= 0 ? model.clips[std::size_t(clip)].duration() : 0.0f;
    const int samples = duration > 0.0f ? 16 : 1;
    for (int k = 0; k < samples; ++k) {
        for (const auto& mesh : animation::pose_model(model, clip, duration * float(k) / float(samples))) {
            for (const auto& p : mesh.positions) {
                b.min = glm::min(b.min, p);
                b.max = glm::max(b.max, p);
            }
        }
    }
    if (b.min.x > b.max.x) b.min = b.max = glm::vec3(0.0f);
    return b;
}

engine::Camera frame_camera(const Bounds& bounds, std::optional<glm::vec3> position, float margin) {
    const float radius = std::max(bounds.radius(), 1e-3f);
    const glm::vec3 center = bounds.center();
    engine::Camera camera;
    camera.target = center;
    camera.fov_y_degrees = 40.0f;
    if (position) {
        camera.position = *position;
    } else {
        const float distance = radius / std::sin(glm::radians(camera.fov_y_degrees * 0.5f)) * margin;
        camera.position = center + distance * glm::normalize(glm::vec3(0.45f, 0.3f, 1.0f));
    }
    const float distance = glm::length(camera.position - center);
    camera.near_plane = std::max(1e-3f, (distance - radius) * 0.25f);
    camera.far_plane = distance + radius * 40.0f;
    return camera;
}

std::optional<glm::vec3> parse_camera(cli::Args& args) {
    const auto camera = args.value_or("--camera", "auto");
    if (camera == "auto") return std::nullopt;
    const auto v = cli::parse_numbers("--camera", camera, 3);
    return glm::vec3(float(v[0]), float(v[1]), float(v[2]));
}

}  // namespace sinew::samples
