#pragma once
// Framing a model: which clip plays, the bounds it sweeps while playing, and a camera that
// fits them. GL-free, so the software-rasterizer sample and the GL scenes frame alike.
#include "cli.hpp"

#include <sinew/animation/model.hpp>
#include <sinew/engine/camera.hpp>

#include <glm/glm.hpp>

#include <optional>
#include <string>

namespace sinew::samples {

// "walk", "1": the clip's index; "" the first clip, or -1 (the rest pose) without clips.
// Throws naming the clips there are.
int find_clip(const animation::Model& model, const std::string& clip);

// Animated bounds of a model playing a clip: the CPU-skinned vertices at 16 times.
struct Bounds {
    glm::vec3 min{0.0f}, max{0.0f};
    glm::vec3 center() const { return 0.5f * (min + max); }
    float radius() const { return 0.5f * glm::length(max - min); }
};
Bounds animated_bounds(const animation::Model& model, int clip);

// Looks at the bounds' centre from `position`, or by default from the front, a little to the
// right and above, at `margin` times the distance where the bounding sphere just fills the
// vertical field of view (1.25: it fills about 80%, leaving room for a ground around it).
engine::Camera frame_camera(const Bounds& bounds, std::optional<glm::vec3> position, float margin);

// `--camera auto|x,y,z`: empty for auto.
std::optional<glm::vec3> parse_camera(cli::Args& args);

}  // namespace sinew::samples
