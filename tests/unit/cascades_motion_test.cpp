// Issue 14: the cascades stay stable while the demo walks with its root motion and the camera
// follows it (sinew render --demo --motion): the follow camera only translates, by a few
// texels a frame, so with stable cascades every cascade keeps its size and its texel grid stays
// put in the world (no shimmer on static shadows); the tight fit, the contrast, slides.
#include <sinew/shadows/cascades.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../worst.hpp"

using namespace sinew::shadows;

namespace {

struct Drift {
    float phase = 0.0f;  // texels, worst over cascades and frames, both axes
    float size = 0.0f;   // relative change of the light box width
};

float phase_distance(float a, float b) {
    const float d = std::abs((a - std::floor(a)) - (b - std::floor(b)));
    return std::min(d, 1.0f - d);
}

Drift follow_the_walk(bool stable) {
    CascadeSettings s;
    s.count = 4;
    s.resolution = 2048;
    s.stable = stable;
    // As the --motion scene has them: the light from above the front right, the walk's 0.6974
    // units a second along +Z from z = -1.7, the camera framing it from the front, the scene's
    // bounds (ground, boxes and the whole path) fixed.
    const glm::vec3 light = -glm::normalize(glm::vec3(0.6f, 1.0f, 0.8f));
    const Aabb scene{{-6.0f, 0.0f, -40.0f}, {6.0f, 5.0f, 7.0f}};
    const glm::vec3 eye(0.9f, 1.6f, 3.2f), look(0.0f, 0.9f, 0.0f);
    auto camera_at = [&](float seconds) {
        const glm::vec3 follow(0.0f, 0.0f, -1.7f + 0.6974f * seconds);
        CascadeCamera c;
        c.view = glm::lookAt(eye + follow, look + follow, glm::vec3(0, 1, 0));
        c.fov_y_degrees = 45.0f;
        c.aspect = 4.0f / 3.0f;
        c.near_plane = 0.1f;
        c.far_plane = 50.0f;
        return c;
    };
    const CascadeSet first = compute_cascades(s, camera_at(0.0f), light, scene);
    Drift drift;
    for (int frame = 1; frame <= 180; ++frame) {  // six seconds at 30 fps
        const CascadeSet set = compute_cascades(s, camera_at(float(frame) / 30.0f), light, scene);
        for (int i = 0; i < s.count; ++i) {
            const Cascade& a = first.cascades[std::size_t(i)];
            const Cascade& b = set.cascades[std::size_t(i)];
            const glm::vec3 pa = shadow_texel_position(a, s.resolution, glm::vec3(0.0f));
            const glm::vec3 pb = shadow_texel_position(b, s.resolution, glm::vec3(0.0f));
            drift.phase = sinew::test::worse(sinew::test::worse(drift.phase, phase_distance(pa.x, pb.x)), phase_distance(pa.y, pb.y));
            drift.size = sinew::test::worse(drift.size, std::abs(b.box_max.x - a.box_max.x) / a.box_max.x);
        }
    }
    return drift;
}

}  // namespace

TEST(CascadeStability, TheFollowCameraOfTheWalkingDemoDoesNotShimmer) {
    const Drift stable = follow_the_walk(true), tight = follow_the_walk(false);
    EXPECT_LT(stable.phase, 2e-3f);
    EXPECT_LT(stable.size, 1e-5f);
    EXPECT_GT(tight.phase, 0.05f);
    std::printf("following the walk: stable %.5f texel, %.2e size; tight %.5f texel\n", double(stable.phase),
                double(stable.size), double(tight.phase));
}
