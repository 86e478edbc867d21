// The handbook's visibility and blending chapter in four panels:
//   top left      two quads drawn near first, far second, without a depth buffer: the far one
//                 wrongly covers the near one (the painter's algorithm needs sorted input);
//   top right     the same order with the depth test: the near quad stays in front;
//   bottom left   two coplanar quads far from the camera: left half as they are (z-fighting),
//                 right half with glPolygonOffset on the second (the fight is gone);
//   bottom right  green at alpha 0.5 over yellow with GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA:
//                 the overlap is (0.5, 1, 0), the handbook's worked example.
#include "lit.hpp"
#include "sample.hpp"

#include <sinew/engine/camera.hpp>
#include <sinew/engine/mesh.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

namespace {

using namespace sinew;

class DepthAndBlending final : public samples::Sample {
public:
    explicit DepthAndBlending(samples::SampleContext& s)
        : program_(engine::build_program(s.shaders, s.context.api(), {"lit.vert", "color.frag"})),
          quad_(engine::upload(quad_data())) {}

    void draw(const samples::Frame& frame) override {
        const int w = frame.width / 2, h = frame.height / 2;
        program_.use();
        // GL's viewport origin is the bottom left: the bottom row of panels is at y = 0.
        painter({0, h, w, frame.height - h}, false);
        painter({w, h, frame.width - w, frame.height - h}, true);
        z_fight({0, 0, w / 2, h}, false);
        z_fight({w / 2, 0, w - w / 2, h}, true);
        blending({w, 0, frame.width - w, h});
        glDisable(GL_SCISSOR_TEST);
    }

private:
    struct Rect {
        int x, y, w, h;
    };

    // A unit quad in XY facing +Z. The second z-fight quad is this one turned a quarter about
    // its normal: the same square, split along the other diagonal, so the two interpolate
    // depth over different triangles and round differently: the fight.
    static engine::MeshData quad_data() {
        engine::MeshData m;
        const glm::vec3 n(0, 0, 1);
        m.vertices = {{{-1, -1, 0}, n, {0, 0}}, {{1, -1, 0}, n, {1, 0}}, {{1, 1, 0}, n, {1, 1}}, {{-1, 1, 0}, n, {0, 1}}};
        m.indices = {0, 1, 2, 0, 2, 3};
        return m;
    }

    void begin_panel(const Rect& r, glm::vec3 clear) {
        glViewport(r.x, r.y, r.w, r.h);
        glScissor(r.x, r.y, r.w, r.h);
        glEnable(GL_SCISSOR_TEST);
        glClearColor(clear.r, clear.g, clear.b, 1.0f);
        glDepthMask(GL_TRUE);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }

    void quad(const glm::mat4& model, const glm::mat4& view, const glm::mat4& projection, glm::vec4 color) {
        samples::set_transforms(program_, model, view, projection);
        glUniform4fv(program_.uniform("uColor"), 1, &color[0]);
        quad_.draw();
    }

    void painter(const Rect& r, bool depth_test) {
        begin_panel(r, {0.12f, 0.12f, 0.14f});
        if (depth_test)
            glEnable(GL_DEPTH_TEST);
        else
            glDisable(GL_DEPTH_TEST);
        glDisable(GL_BLEND);
        engine::Camera camera;
        camera.position = {0, 0, 0};
        camera.target = {0, 0, -1};
        const auto projection = camera.projection(float(r.w) / float(r.h));
        const auto view = camera.view();
        // Near red quad first, then the far blue one, which is larger on screen behind it.
        quad(glm::scale(glm::translate(glm::mat4(1), {-0.25f, 0.1f, -2.0f}), glm::vec3(0.45f)), view, projection,
             {0.9f, 0.15f, 0.1f, 1.0f});
        quad(glm::scale(glm::translate(glm::mat4(1), {0.4f, -0.2f, -4.0f}), glm::vec3(1.1f)), view, projection,
             {0.15f, 0.3f, 0.9f, 1.0f});
    }

    void z_fight(const Rect& r, bool polygon_offset) {
        begin_panel(r, {0.12f, 0.12f, 0.14f});
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDisable(GL_BLEND);
        engine::Camera camera;
        camera.position = {0, 0, 0};
        camera.target = {0, 0, -1};
        camera.near_plane = 0.05f;  // a poor near/far ratio, as in the handbook's decal example
        camera.far_plane = 2000.0f;
        const auto projection = camera.projection(float(r.w) / float(r.h));
        const auto view = camera.view();
        const glm::mat4 plane = glm::rotate(glm::translate(glm::mat4(1), {0, 0, -60.0f}), glm::radians(-70.0f), {1, 0, 0});
        quad(glm::scale(plane, glm::vec3(25.0f)), view, projection, {0.9f, 0.15f, 0.1f, 1.0f});
        if (polygon_offset) {
            // Pull the second quad towards the camera by its slope plus one depth unit.
            glEnable(GL_POLYGON_OFFSET_FILL);
            glPolygonOffset(-1.0f, -1.0f);
        }
        quad(glm::scale(glm::rotate(plane, glm::radians(90.0f), {0, 0, 1}), glm::vec3(25.0f)), view, projection,
             {0.2f, 0.85f, 0.25f, 1.0f});
        glDisable(GL_POLYGON_OFFSET_FILL);
    }

    void blending(const Rect& r) {
        begin_panel(r, {0.12f, 0.12f, 0.14f});
        glDisable(GL_DEPTH_TEST);
        engine::Camera camera;
        camera.projection_kind = engine::Camera::Projection::orthographic;
        camera.position = {0, 0, 1};
        camera.ortho_height = 2.0f;
        const auto projection = camera.projection(float(r.w) / float(r.h));
        const auto view = camera.view();
        quad(glm::scale(glm::translate(glm::mat4(1), {-0.3f, 0, 0}), {0.5f, 0.6f, 1}), view, projection,
             {1.0f, 1.0f, 0.0f, 1.0f});
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        quad(glm::scale(glm::translate(glm::mat4(1), {0.3f, 0, 0}), {0.5f, 0.6f, 1}), view, projection,
             {0.0f, 1.0f, 0.0f, 0.5f});
        glDisable(GL_BLEND);
    }

    engine::Program program_;
    engine::Mesh quad_;
};

}  // namespace

int main(int argc, char** argv) {
    return samples::run_sample(argc, argv, "06_depth_and_blending",
                               [](samples::SampleContext& s) { return std::make_unique<DepthAndBlending>(s); });
}
