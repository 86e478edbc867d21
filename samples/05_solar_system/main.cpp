// A solar system through the transform hierarchy: each planet orbits the sun through an
// "orbit" node that turns, and spins on its own node below it; the moon's orbit hangs under
// the earth's anchor, so it follows the earth without taking on its spin. The sun is
// emissive and is the point light that lights the others.
#include "lit.hpp"
#include "sample.hpp"

#include <sinew/engine/camera.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/transform.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

#include <vector>

namespace {

using namespace sinew;

struct Body {
    int orbit_node;     // turns about +Y at orbit_speed, offset from its parent by distance
    int body_node;      // spins about its own axis and carries the radius as scale
    float orbit_phase;  // radians at time 0
    float orbit_speed;  // radians per second
    float spin_speed;
    samples::PhongMaterial material;
};

class SolarSystem final : public samples::Sample {
public:
    explicit SolarSystem(samples::SampleContext& s)
        : program_(engine::build_program(s.shaders, s.context.api(), {"lit.vert", "lit.frag"})),
          sphere_(engine::upload(engine::make_sphere(1.0f, 24, 48))) {
        const int root = tree_.add(engine::TransformTree::no_parent);
        samples::PhongMaterial sun;
        sun.color = {1.0f, 0.8f, 0.3f, 1.0f};
        sun.ambient = sun.diffuse = 0.0f;
        sun.emissive = sun_color;
        add_body(root, 0.0f, 1.0f, 0.0f, 0.3f, sun);
        const int earth = add_body(root, 3.2f, 0.45f, 0.6f, 2.0f, planet({0.25f, 0.45f, 0.95f}));
        add_body(root, 1.8f, 0.25f, 1.1f, 1.0f, planet({0.7f, 0.65f, 0.6f}));
        add_body(root, 5.0f, 0.6f, 0.3f, 1.5f, planet({0.85f, 0.45f, 0.25f}));
        add_body(earth, 0.9f, 0.15f, 2.5f, 0.0f, planet({0.8f, 0.8f, 0.8f}));
        camera_.position = {0.0f, 5.5f, 8.5f};
    }

    static constexpr glm::vec3 sun_color{1.0f, 0.85f, 0.3f};

    void draw(const samples::Frame& frame) override {
        glClearColor(0.01f, 0.01f, 0.03f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glEnable(GL_CULL_FACE);
        const float t = float(frame.time);
        for (const auto& b : bodies_) {
            tree_.local(b.orbit_node).rotation = glm::angleAxis(b.orbit_phase + b.orbit_speed * t, glm::vec3(0, 1, 0));
            tree_.local(b.body_node).rotation = glm::angleAxis(b.spin_speed * t, glm::vec3(0, 1, 0));
        }
        tree_.update();
        const glm::mat4 view = camera_.view();
        program_.use();
        const glm::mat4 projection = camera_.projection(float(frame.width) / float(frame.height));
        samples::set_light(program_, glm::vec3(tree_.world(bodies_[0].body_node)[3]), view);
        glUniform1i(program_.uniform("uUseTexture"), 0);
        for (const auto& b : bodies_) {
            samples::set_transforms(program_, tree_.world(b.body_node), view, projection);
            samples::set_material(program_, b.material);
            sphere_.draw();
        }
    }

private:
    static samples::PhongMaterial planet(glm::vec3 color) {
        samples::PhongMaterial m;
        m.color = glm::vec4(color, 1.0f);
        m.ambient = 0.05f;
        m.diffuse = 1.0f;
        m.specular = 0.3f;
        return m;
    }

    // orbit (turns about the parent) -> anchor (at the orbit distance) -> body (spins, scaled).
    // Returns the anchor, under which moons hang: they follow the planet, not its spin or size.
    int add_body(int parent, float distance, float radius, float orbit_speed, float spin_speed,
                 const samples::PhongMaterial& material) {
        const int orbit = tree_.add(parent);
        engine::Transform anchor;
        anchor.translation = {distance, 0.0f, 0.0f};
        const int anchor_node = tree_.add(orbit, anchor);
        engine::Transform body;
        body.scale = glm::vec3(radius);
        const int body_node = tree_.add(anchor_node, body);
        // Spread the bodies around their orbits so they do not start in a line.
        const float phase = float(bodies_.size()) * 2.4f;
        bodies_.push_back({orbit, body_node, phase, orbit_speed, spin_speed, material});
        return anchor_node;
    }

    engine::Program program_;
    engine::Mesh sphere_;
    engine::TransformTree tree_;
    std::vector<Body> bodies_;
    engine::Camera camera_;
};

}  // namespace

int main(int argc, char** argv) {
    return samples::run_sample(argc, argv, "05_solar_system",
                               [](samples::SampleContext& s) { return std::make_unique<SolarSystem>(s); });
}
