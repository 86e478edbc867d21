// The --motion demo scene (issue 14) as `sinew render --demo --motion` draws it: the walk's root
// motion blended through the Animator, the procedural turn, the feet placed on the step and the
// follow camera. Drawn into a small target on headless EGL; the checks are on the pose.
#include "scene.hpp"

#include <sinew/demo/character.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/platform/context.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace sinew;

namespace {

constexpr float stride = 2.0f * 0.3487f;  // demo::make_walk_motion(): metres a second
// The step (scene.cpp): a box 14 cm high across the path.
constexpr float step_top = 0.14f;
constexpr glm::vec2 step_min(-0.8f, -0.2f), step_max(0.8f, 0.7f);

struct Fixture {
    std::unique_ptr<engine::Context> context = platform::create_headless_context({});
    engine::ShaderLibrary shaders;
    engine::RenderTarget target{64, 48};

    viewer::Scene scene() {
        viewer::SceneOptions o;
        o.clip = "walk";
        o.motion = true;
        return viewer::Scene(*context, shaders, o);
    }
    void draw(viewer::Scene& s, float t) {
        target.bind();
        s.draw(t, 64, 48);
    }
    // The pose alone, as draw() makes it.
    static void animate(viewer::Scene& s, float t) {
        animation::AnimatorInput input;
        input.base = {s.clip(), t, animation::Wrap::loop};
        s.animate(input);
    }
};

glm::vec3 joint_world(const viewer::Scene& s, std::int32_t j) {
    return glm::vec3(s.character_world() * s.joint_models()[std::size_t(j)][3]);
}

// How far inside the step's footprint a world point is (negative outside).
float inside_step(glm::vec3 p) {
    return std::min({p.x - step_min.x, step_max.x - p.x, p.z - step_min.y, step_max.y - p.z});
}

}  // namespace

TEST(MotionScene, TheWalkGoesStraightOverTheStepThenTurnsLeftAndTheCameraFollows) {
    Fixture f;
    viewer::Scene s = f.scene();
    f.draw(s, 0.0f);  // once drawn, the rest only posed
    const glm::vec3 start(s.character_world()[3]);
    const glm::vec3 camera_offset = s.camera().position - start;
    // Straight ahead along +Z until the turn begins at 3.6 s: the walk's own stride.
    Fixture::animate(s, 3.5f);
    const glm::mat4 straight = s.character_world();
    EXPECT_NEAR(straight[3].x, start.x, 1e-4f);
    EXPECT_NEAR(straight[3].z - start.z, 3.5f * stride, 1e-3f);
    EXPECT_NEAR(straight[2].z, 1.0f, 1e-6f);
    // By 6 s it has turned a quarter left (+Z forward to +X) and walked on that way.
    Fixture::animate(s, 6.0f);
    const glm::mat4 turned = s.character_world();
    EXPECT_NEAR(turned[2].x, 1.0f, 1e-4f);
    EXPECT_NEAR(turned[2].z, 0.0f, 1e-2f);
    EXPECT_GT(turned[3].x - straight[3].x, 0.5f);
    // The camera keeps its offset from the character.
    const glm::vec3 offset = s.camera().position - glm::vec3(turned[3]);
    EXPECT_LT(glm::length(offset - camera_offset), 1e-4f);
    // Where a frame is does not depend on the frames drawn before it.
    viewer::Scene direct = f.scene();
    Fixture::animate(direct, 5.3f);
    for (float t = 0.0f; t <= 5.3f; t += 0.125f) Fixture::animate(s, t);
    Fixture::animate(s, 5.3f);
    EXPECT_LT(glm::length(glm::vec3(direct.character_world()[3] - s.character_world()[3])), 1e-5f);
}

TEST(MotionScene, TheFeetArePlantedOnTheStepAndNeverJump) {
    Fixture f;
    viewer::Scene s = f.scene();
    const auto& sk = s.model().skeleton;
    const std::int32_t ankles[] = {sk.find("l_foot"), sk.find("r_foot")};
    ASSERT_GE(ankles[0], 0);
    ASSERT_GE(ankles[1], 0);
    // 60 frames a second through the whole path: on flat ground first (the lowest an ankle gets
    // there is its planted height), then over the step.
    float flat_low = 1e9f, step_low = 1e9f, flat_move = 0.0f, largest_move = 0.0f;
    int frames_on_step = 0;
    glm::vec3 last[2];
    for (int frame = 0; frame <= 360; ++frame) {
        Fixture::animate(s, float(frame) / 60.0f);
        for (int i = 0; i < 2; ++i) {
            const glm::vec3 p = joint_world(s, ankles[i]);
            if (frame > 0) {
                const float move = glm::length(p - last[i]);
                (frame <= 60 ? flat_move : largest_move) = std::max(frame <= 60 ? flat_move : largest_move, move);
            }
            last[i] = p;
            if (frame < 60) flat_low = std::min(flat_low, p.y);
            if (inside_step(p) > 0.1f) {
                step_low = std::min(step_low, p.y);
                ++frames_on_step;
            }
        }
    }
    EXPECT_GT(frames_on_step, 60) << "the path crosses the step";
    // On the step the feet stand on its top: their planted height above it, within 1 cm.
    EXPECT_NEAR(step_low - step_top, flat_low, 0.01f);
    // A foot moves with the walk: over the step and in the turn never more in a 60th of a
    // second than 1.3 times a swinging foot on flat ground (3.5 cm; 4.3 cm measured, the rise
    // onto the step added); over a hard edge a foot jumped by the step's height (15 cm).
    EXPECT_GT(flat_move, 0.03f);
    EXPECT_LT(largest_move, 1.3f * flat_move) << "on flat ground " << flat_move;
}
