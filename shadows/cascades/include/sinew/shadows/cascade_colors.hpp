#pragma once
// The cascade tints: the C++ diagram draws with them and ShadowUniforms passes the same
// list to shadow.glsl (uShadowCascadeColors), so both views agree.
#include <sinew/shadows/cascades.hpp>

#include <glm/glm.hpp>

#include <array>

namespace sinew::shadows {

inline constexpr std::array<glm::vec3, max_cascades> cascade_colors = {{
    {1.0f, 0.25f, 0.2f},   // red
    {0.25f, 0.9f, 0.3f},   // green
    {0.3f, 0.45f, 1.0f},   // blue
    {1.0f, 0.9f, 0.2f},    // yellow
    {0.9f, 0.35f, 0.95f},  // magenta
    {0.2f, 0.9f, 0.95f},   // cyan
    {1.0f, 0.6f, 0.15f},   // orange
    {0.7f, 0.7f, 0.7f},    // grey
}};

}  // namespace sinew::shadows
