// The spinning cube with a texture through UV coordinates, loaded through OpenImageIO
// (samples/assets/crate.png by default, --texture FILE for another).
#include "lit.hpp"
#include "sample.hpp"

#include <sinew/engine/camera.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/texture.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

namespace {

using namespace sinew;

class TexturedCube final : public samples::Sample {
public:
    explicit TexturedCube(samples::SampleContext& s)
        : program_(engine::build_program(s.shaders, s.context.api(), {"lit.vert", "lit.frag"})),
          mesh_(engine::upload(engine::make_cube())),
          texture_(engine::load_texture(s.args.value_or("--texture", (samples::assets_folder() / "crate.png").string()))) {
        camera_.position = {0.0f, 1.2f, 3.2f};
    }

    void draw(const samples::Frame& frame) override {
        glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glEnable(GL_CULL_FACE);
        const float angle = float(frame.time) * glm::radians(45.0f);
        const glm::mat4 model = glm::rotate(glm::mat4(1.0f), angle, glm::normalize(glm::vec3(0.2f, 1.0f, 0.1f)));
        const glm::mat4 view = camera_.view();
        program_.use();
        samples::set_transforms(program_, model, view, camera_.projection(float(frame.width) / float(frame.height)));
        samples::set_light(program_, {2.0f, 3.0f, 4.0f}, view);
        samples::PhongMaterial material;
        material.ambient = 0.3f;
        material.diffuse = 0.7f;
        samples::set_material(program_, material);
        texture_.bind(0);
        glUniform1i(program_.uniform("uTexture"), 0);
        glUniform1i(program_.uniform("uUseTexture"), 1);
        mesh_.draw();
    }

private:
    engine::Program program_;
    engine::Mesh mesh_;
    engine::Texture texture_;
    engine::Camera camera_;
};

}  // namespace

int main(int argc, char** argv) {
    return samples::run_sample(argc, argv, "03_textured_cube",
                               [](samples::SampleContext& s) { return std::make_unique<TexturedCube>(s); }, "[--texture FILE]");
}
