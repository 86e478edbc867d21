// Shader animation: the crate texture scrolls across the cube with a uTime uniform, and a mask
// texture cuts round holes with discard (the handbook's grass technique). Face culling is off,
// so through a hole in a near face the inside of the far faces shows.
#include "lit.hpp"
#include "sample.hpp"

#include <sinew/engine/camera.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/texture.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

namespace {

using namespace sinew;

// White where the surface stays, black in the holes: one big hole in the middle of each face
// and four small ones near the corners.
raster::Image make_hole_mask(int size) {
    raster::Image mask(size, size);
    const glm::vec3 holes[] = {{0.5f, 0.5f, 0.2f},   {0.18f, 0.18f, 0.08f}, {0.82f, 0.18f, 0.08f},
                               {0.18f, 0.82f, 0.08f}, {0.82f, 0.82f, 0.08f}};
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const glm::vec2 uv((float(x) + 0.5f) / float(size), (float(y) + 0.5f) / float(size));
            bool hole = false;
            for (const auto& h : holes) hole = hole || glm::distance(uv, glm::vec2(h)) < h.z;
            auto* p = mask.pixel(x, y);
            p[0] = p[1] = p[2] = hole ? 0 : 255;
            p[3] = 255;
        }
    }
    return mask;
}

class ShaderAnimation final : public samples::Sample {
public:
    explicit ShaderAnimation(samples::SampleContext& s)
        : program_(engine::build_program(s.shaders, s.context.api(), {"lit.vert", "shader_animation.frag"})),
          mesh_(engine::upload(engine::make_cube())),
          texture_(engine::load_texture(s.args.value_or("--texture", (samples::assets_folder() / "crate.png").string()))),
          mask_(make_hole_mask(128), {GL_CLAMP_TO_EDGE, GL_NEAREST, GL_NEAREST, false}) {
        camera_.position = {0.0f, 0.0f, 3.0f};
    }

    void draw(const samples::Frame& frame) override {
        glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDisable(GL_CULL_FACE);
        // A fixed three-quarter view: the middle of the frame looks through the big hole of the
        // front face at the inside of the back face.
        const glm::mat4 model = glm::rotate(glm::rotate(glm::mat4(1.0f), glm::radians(20.0f), {1, 0, 0}),
                                            glm::radians(-25.0f), {0, 1, 0});
        const glm::mat4 view = camera_.view();
        program_.use();
        samples::set_transforms(program_, model, view, camera_.projection(float(frame.width) / float(frame.height)));
        glUniform1f(program_.uniform("uTime"), float(frame.time));
        glUniform2f(program_.uniform("uScrollSpeed"), 0.25f, 0.1f);
        texture_.bind(0);
        mask_.bind(1);
        glUniform1i(program_.uniform("uTexture"), 0);
        glUniform1i(program_.uniform("uMask"), 1);
        mesh_.draw();
    }

private:
    engine::Program program_;
    engine::Mesh mesh_;
    engine::Texture texture_;
    engine::Texture mask_;
    engine::Camera camera_;
};

}  // namespace

int main(int argc, char** argv) {
    return samples::run_sample(argc, argv, "04_shader_animation",
                               [](samples::SampleContext& s) { return std::make_unique<ShaderAnimation>(s); }, "[--texture FILE]");
}
