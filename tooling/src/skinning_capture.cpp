#include <sinew/animation/error.hpp>
#include <sinew/tooling/skinning_capture.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <cstring>

namespace sinew::tooling {

SkinningCapture::SkinningCapture(const engine::ShaderLibrary& shaders, engine::Api api, const engine::SkinnedModel& model)
    : model_(&model) {
    const char* const captured[] = {"vSkinnedPosition", "vSkinnedNormal"};
    program_ = engine::build_program(shaders, api,
                                     {"skinned.vert", "color.frag", model.skinning_defines() + "#define SINEW_CAPTURE 1\n", captured});
}

SkinningCapture::Skinned SkinningCapture::skin(const engine::ModelPalettes& palettes, std::size_t mesh) const {
    model_->check(palettes);
    const auto& source = model_->model().meshes.at(mesh);
    const auto count = GLsizei(source.vertex_count());
    Skinned out;
    if (count == 0) return out;
    // Interleaved: position, normal per vertex.
    std::vector<glm::vec3> captured(source.vertex_count() * 2);
    engine::BufferHandle feedback = engine::make_buffer();
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, feedback.get());
    glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, GLsizeiptr(captured.size() * sizeof(glm::vec3)), nullptr, GL_STATIC_READ);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, feedback.get());
    program_.use();
    const glm::mat4 identity(1.0f);
    glUniformMatrix4fv(program_.uniform("uModel"), 1, GL_FALSE, glm::value_ptr(identity));
    glUniformMatrix4fv(program_.uniform("uView"), 1, GL_FALSE, glm::value_ptr(identity));
    glUniformMatrix4fv(program_.uniform("uProjection"), 1, GL_FALSE, glm::value_ptr(identity));
    engine::upload_palette(program_.uniform("uPalette"), palettes.meshes[mesh]);
    // One point per vertex, in vertex order, nothing rasterized.
    glEnable(GL_RASTERIZER_DISCARD);
    glBindVertexArray(model_->parts()[mesh].mesh.vertex_array());
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, count);
    glEndTransformFeedback();
    glBindVertexArray(0);
    glDisable(GL_RASTERIZER_DISCARD);
    const void* mapped = glMapBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                                          GLsizeiptr(captured.size() * sizeof(glm::vec3)), GL_MAP_READ_BIT);
    if (mapped) std::memcpy(captured.data(), mapped, captured.size() * sizeof(glm::vec3));
    glUnmapBuffer(GL_TRANSFORM_FEEDBACK_BUFFER);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
    if (!mapped) throw Error("skinning: transform feedback buffer could not be read");
    out.positions.reserve(source.vertex_count());
    out.normals.reserve(source.vertex_count());
    for (std::size_t v = 0; v < source.vertex_count(); ++v) {
        out.positions.push_back(captured[2 * v]);
        out.normals.push_back(captured[2 * v + 1]);
    }
    return out;
}

}  // namespace sinew::tooling
