// The handbook's lighting models side by side on two spheres under one point light, computed
// in view space with its uniforms: Lambert (ambient + diffuse) on the left, Phong (ambient +
// diffuse + specular, shininess 40) on the right.
#include "lit.hpp"
#include "sample.hpp"

#include <sinew/engine/camera.hpp>
#include <sinew/engine/mesh.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

namespace {

using namespace sinew;

class Lighting final : public samples::Sample {
public:
    explicit Lighting(samples::SampleContext& s)
        : program_(engine::build_program(s.shaders, s.context.api(), {"lit.vert", "lit.frag"})),
          sphere_(engine::upload(engine::make_sphere(1.0f, 48, 96))) {
        camera_.position = {0.0f, 0.0f, 6.0f};
    }

    void draw(const samples::Frame& frame) override {
        glClearColor(0.05f, 0.05f, 0.07f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glEnable(GL_CULL_FACE);
        const glm::mat4 view = camera_.view();
        const glm::mat4 projection = camera_.projection(float(frame.width) / float(frame.height));
        // The light circles slowly above the spheres so animation frames differ.
        const float a = float(frame.time) * 0.5f;
        const glm::vec3 light(4.0f * std::sin(a), 3.0f, 4.0f * std::cos(a) + 2.0f);
        program_.use();
        samples::set_light(program_, light, view);
        glUniform1i(program_.uniform("uUseTexture"), 0);
        samples::PhongMaterial m;
        m.color = {0.3f, 0.6f, 0.95f, 1.0f};
        m.ambient = 0.1f;
        m.diffuse = 0.9f;
        m.specular = 0.0f;
        samples::set_material(program_, m);
        samples::set_transforms(program_, glm::translate(glm::mat4(1), {-1.3f, 0, 0}), view, projection);
        sphere_.draw();
        m.specular = 1.0f;
        m.shininess = 40.0f;
        samples::set_material(program_, m);
        samples::set_transforms(program_, glm::translate(glm::mat4(1), {1.3f, 0, 0}), view, projection);
        sphere_.draw();
    }

private:
    engine::Program program_;
    engine::Mesh sphere_;
    engine::Camera camera_;
};

}  // namespace

int main(int argc, char** argv) {
    return samples::run_sample(argc, argv, "07_lighting",
                               [](samples::SampleContext& s) { return std::make_unique<Lighting>(s); });
}
