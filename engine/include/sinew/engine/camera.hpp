#pragma once
// Cameras: perspective or orthographic projection with a look-at view, and an orbit rig.
// Right-handed, looking down -Z in view space, GL clip space (depth -1..1).
#include <glm/glm.hpp>

namespace sinew::engine {

struct Camera {
    enum class Projection { perspective, orthographic };

    glm::vec3 position{0, 0, 5};
    glm::vec3 target{0, 0, 0};
    glm::vec3 up{0, 1, 0};
    Projection projection_kind = Projection::perspective;
    float fov_y_degrees = 45.0f;  // perspective
    float ortho_height = 2.0f;    // orthographic: the visible height in world units
    float near_plane = 0.1f;
    float far_plane = 100.0f;

    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;
    glm::mat4 view_projection(float aspect) const { return projection(aspect) * view(); }
};

// Orbits a target: yaw about +Y, pitch above the horizon, at a distance.
struct OrbitCamera {
    glm::vec3 target{0, 0, 0};
    float distance = 5.0f;
    float yaw_degrees = 0.0f;
    float pitch_degrees = 20.0f;

    glm::vec3 position() const;
    void rotate(float yaw_delta, float pitch_delta);  // pitch kept inside (-89, 89)
    void zoom(float factor);                          // distance *= factor, kept positive
    Camera camera(float fov_y_degrees = 45.0f, float near_plane = 0.1f, float far_plane = 100.0f) const;
};

}  // namespace sinew::engine
