// The handbook's first program: one triangle whose vertex colors the rasterizer interpolates
// (attribute -> varying -> fragment). Its centroid sits at the centre of the frame, where the
// color must be the average of the three vertex colors.
#include "sample.hpp"

#include <sinew/engine/mesh.hpp>

#include <epoxy/gl.h>
#include <glm/glm.hpp>

namespace {

using namespace sinew;

struct Vertex {
    glm::vec4 position;
    glm::vec3 color;
};

class Triangle final : public samples::Sample {
public:
    explicit Triangle(samples::SampleContext& s)
        : program_(engine::build_program(s.shaders, s.context.api(), {"triangle.vert", "triangle.frag"})) {
        const Vertex vertices[] = {
            {{-0.9f, -0.5f, 0.0f, 1.0f}, {1, 0, 0}},
            {{0.9f, -0.5f, 0.0f, 1.0f}, {0, 1, 0}},
            {{0.0f, 1.0f, 0.0f, 1.0f}, {0, 0, 1}},
        };
        const engine::VertexAttribute attributes[] = {
            {0, 4, GL_FLOAT, offsetof(Vertex, position)},
            {1, 3, GL_FLOAT, offsetof(Vertex, color)},
        };
        const std::uint32_t indices[] = {0, 1, 2};
        mesh_ = engine::Mesh(std::as_bytes(std::span(vertices)), sizeof(Vertex), attributes, indices);
    }

    void draw(const samples::Frame&) override {
        glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        program_.use();
        const glm::mat4 identity(1.0f);
        glUniformMatrix4fv(program_.uniform("uModelViewProjection"), 1, GL_FALSE, &identity[0][0]);
        mesh_.draw();
    }

private:
    engine::Program program_;
    engine::Mesh mesh_;
};

}  // namespace

int main(int argc, char** argv) {
    return samples::run_sample(argc, argv, "01_triangle",
                               [](samples::SampleContext& s) { return std::make_unique<Triangle>(s); });
}
