#include <sinew/engine/camera.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

namespace sinew::engine {

glm::mat4 Camera::view() const { return glm::lookAt(position, target, up); }

glm::mat4 Camera::projection(float aspect) const {
    if (projection_kind == Projection::orthographic) {
        const float h = ortho_height * 0.5f, w = h * aspect;
        return glm::ortho(-w, w, -h, h, near_plane, far_plane);
    }
    return glm::perspective(glm::radians(fov_y_degrees), aspect, near_plane, far_plane);
}

glm::vec3 OrbitCamera::position() const {
    const float yaw = glm::radians(yaw_degrees), pitch = glm::radians(pitch_degrees);
    return target + distance * glm::vec3(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
}

void OrbitCamera::rotate(float yaw_delta, float pitch_delta) {
    yaw_degrees += yaw_delta;
    pitch_degrees = std::clamp(pitch_degrees + pitch_delta, -89.0f, 89.0f);
}

void OrbitCamera::zoom(float factor) { distance = std::max(1e-3f, distance * factor); }

Camera OrbitCamera::camera(float fov_y_degrees, float near_plane, float far_plane) const {
    Camera c;
    c.position = position();
    c.target = target;
    c.fov_y_degrees = fov_y_degrees;
    c.near_plane = near_plane;
    c.far_plane = far_plane;
    return c;
}

}  // namespace sinew::engine
