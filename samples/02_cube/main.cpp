// A cube spinning about a tilted axis: model, view and projection from GLM, depth test on.
#include "lit.hpp"
#include "sample.hpp"

#include <sinew/engine/camera.hpp>
#include <sinew/engine/mesh.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

namespace {

using namespace sinew;

class Cube final : public samples::Sample {
public:
    explicit Cube(samples::SampleContext& s)
        : program_(engine::build_program(s.shaders, s.context.api(), {"lit.vert", "lit.frag"})),
          mesh_(engine::upload(engine::make_cube())) {
        camera_.position = {0.0f, 1.2f, 3.2f};
    }

    void draw(const samples::Frame& frame) override {
        glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glEnable(GL_CULL_FACE);
        const float angle = float(frame.time) * glm::radians(60.0f);  // 60 degrees a second
        const glm::mat4 model = glm::rotate(glm::mat4(1.0f), angle, glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f)));
        const glm::mat4 view = camera_.view();
        program_.use();
        samples::set_transforms(program_, model, view, camera_.projection(float(frame.width) / float(frame.height)));
        samples::set_light(program_, {2.0f, 3.0f, 4.0f}, view);
        samples::PhongMaterial material;
        material.color = {0.95f, 0.55f, 0.2f, 1.0f};
        samples::set_material(program_, material);
        glUniform1i(program_.uniform("uUseTexture"), 0);
        mesh_.draw();
    }

private:
    engine::Program program_;
    engine::Mesh mesh_;
    engine::Camera camera_;
};

}  // namespace

int main(int argc, char** argv) {
    return samples::run_sample(argc, argv, "02_cube", [](samples::SampleContext& s) { return std::make_unique<Cube>(s); });
}
