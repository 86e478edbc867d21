#pragma once
// `sinew render --follow`: the camera keeps its framing of a model that travels (a capture that
// walks off across the floor), moving with the root joint's path over the ground. The path is
// smoothed over a second, so the hips' sway does not shake the picture.
#include "../common/framing.hpp"

#include <sinew/animation/model.hpp>
#include <sinew/engine/camera.hpp>

#include <cstdint>
#include <optional>

namespace sinew::viewer {

class FollowCamera {
public:
    // `position`: the camera relative to the character; empty frames it automatically.
    FollowCamera(const animation::Model& model, int clip, std::optional<glm::vec3> position);
    engine::Camera at(float seconds) const;
    // The travel (x, z; y is 0) at a time, smoothed.
    glm::vec3 travel(float seconds) const;

private:
    glm::vec3 root(float seconds) const;

    const animation::Model* model_ = nullptr;
    int clip_ = -1;
    std::int32_t joint_ = -1;  // the first joint whose translation moves; -1: nothing travels
    engine::Camera base_;
};

}  // namespace sinew::viewer
