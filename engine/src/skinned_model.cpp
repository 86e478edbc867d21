#include <sinew/animation/bounds.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/engine/skinned_model.hpp>

#include <glm/gtc/type_ptr.hpp>

#include <cstring>
#include <filesystem>
#include <string>

namespace sinew::engine {

Mesh upload_skinned(const animation::SkinnedMesh& mesh) {
    std::vector<SkinnedVertex> vertices(mesh.vertex_count());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        vertices[i] = {mesh.positions[i], mesh.normals[i], i < mesh.uvs.size() ? mesh.uvs[i] : glm::vec2(0.0f),
                       mesh.joint_slots[i], mesh.weights[i]};
    }
    const VertexAttribute attributes[] = {
        {attribute::position, 3, GL_FLOAT, offsetof(SkinnedVertex, position)},
        {attribute::normal, 3, GL_FLOAT, offsetof(SkinnedVertex, normal)},
        {attribute::uv, 2, GL_FLOAT, offsetof(SkinnedVertex, uv)},
        {attribute::joints, 4, GL_UNSIGNED_SHORT, offsetof(SkinnedVertex, joints), true},
        {attribute::weights, 4, GL_FLOAT, offsetof(SkinnedVertex, weights)},
    };
    return Mesh(std::as_bytes(std::span(vertices)), sizeof(SkinnedVertex), attributes, mesh.indices);
}

int palette_capacity(int reserved_vectors) {
    GLint components = 0;
    glGetIntegerv(GL_MAX_VERTEX_UNIFORM_COMPONENTS, &components);
    return std::max(0, (components / 4 - reserved_vectors) / 3);
}

void upload_palette(GLint location, std::span<const animation::AffineRows> rows) {
    glUniform4fv(location, GLsizei(rows.size() * 3), glm::value_ptr(rows.front().rows[0]));
}

std::size_t ModelPalettes::bytes() const {
    std::size_t total = 0;
    for (const auto& m : meshes) total += m.size() * sizeof(animation::AffineRows);
    return total;
}

ModelPalettes make_palettes(const animation::Model& model) {
    ModelPalettes p;
    for (const auto& mesh : model.meshes) p.meshes.emplace_back(mesh.joints.size());
    return p;
}

void compute_palettes(const animation::Model& model, std::span<const glm::mat4> joint_models, ModelPalettes& out) {
    for (std::size_t i = 0; i < model.meshes.size(); ++i) {
        const auto& mesh = model.meshes[i];
        animation::PaletteJob job;
        job.models = joint_models;
        job.joints = mesh.joints;
        job.inverse_bind = mesh.inverse_bind;
        job.rows = out.meshes[i];
        job.run();
    }
}

namespace {

std::string max_joints_define(int joints) { return "#define SINEW_MAX_JOINTS " + std::to_string(joints) + "\n"; }

}  // namespace

SkinnedModel::SkinnedModel(Context& context, const ShaderLibrary& shaders, const animation::Model& model,
                           const std::string& lit_defines)
    : model_(&model) {
    for (const auto& mesh : model.meshes) max_joints_ = std::max(max_joints_, int(mesh.joints.size()));
    const int capacity = palette_capacity();
    if (max_joints_ > capacity)
        throw Error("skinning: " + model.source + ": a mesh needs " + std::to_string(max_joints_) +
                    " joints in one draw, this context holds " + std::to_string(capacity) +
                    " (import with a palette limit to split it)");
    defines_ = max_joints_define(max_joints_);
    set_lit_defines(shaders, context.api(), lit_defines);
    depth_ = build_program(shaders, context.api(),
                           {"shadow_depth.vert", "shadow_depth.frag", defines_ + "#define SINEW_SKINNED 1\n"});
    const char* const captured[] = {"vSkinnedPosition"};
    capture_ = build_program(shaders, context.api(),
                             {"skinned.vert", "color.frag", defines_ + "#define SINEW_CAPTURE 1\n", captured});

    // Textures: a file beside the model, or one embedded in it; a missing one is a warning.
    std::vector<int> material_texture(model.materials.size(), -1);
    for (std::size_t m = 0; m < model.materials.size(); ++m) {
        const auto& material = model.materials[m];
        try {
            if (material.embedded_texture >= 0 && std::size_t(material.embedded_texture) < model.textures.size()) {
                const auto& t = model.textures[std::size_t(material.embedded_texture)];
                Image image;
                if (t.format == "rgba8") {
                    image = Image(t.width, t.height);
                    image.rgba = t.bytes;
                } else {
                    image = decode_image(t.bytes.data(), t.bytes.size(), t.format, model.source + " " + t.name);
                }
                textures_.emplace_back(image);
                material_texture[m] = int(textures_.size()) - 1;
            } else if (material.base_color_texture_found) {
                textures_.push_back(load_texture(material.base_color_texture));
                material_texture[m] = int(textures_.size()) - 1;
            } else if (!material.base_color_texture_written.empty()) {
                context.log("warning: " + model.source + ": texture '" + material.base_color_texture_written +
                            "' of material '" + material.name + "' not found; using its base color");
            }
        } catch (const Error& e) {
            context.log("warning: " + std::string(e.what()) + "; using the base color of material '" + material.name +
                        "'");
        }
    }
    for (const auto& mesh : model.meshes) {
        Part part{upload_skinned(mesh), glm::vec4(0.8f, 0.8f, 0.8f, 1.0f), -1,
                  animation::encloses_volume(mesh.positions, mesh.indices)};
        if (mesh.material >= 0 && std::size_t(mesh.material) < model.materials.size()) {
            part.base_color = model.materials[std::size_t(mesh.material)].base_color;
            part.texture = material_texture[std::size_t(mesh.material)];
        }
        meshes_.push_back(std::move(part));
    }
}

void SkinnedModel::draw_with(const Program& program, const ModelPalettes& palettes, const glm::mat4& world,
                             bool cull_closed) const {
    const GLint palette = program.uniform("uPalette");
    glUniformMatrix4fv(program.uniform("uModel"), 1, GL_FALSE, glm::value_ptr(world));
    // No glGet here: it would stall a threaded driver once per draw. The caller owns the state
    // (shadows' depth pass saves and restores it once).
    if (cull_closed) {
        glFrontFace(GL_CCW);
        glCullFace(glm::determinant(glm::mat3(world)) < 0.0f ? GL_FRONT : GL_BACK);
    }
    for (std::size_t i = 0; i < meshes_.size(); ++i) {
        if (palettes.meshes[i].empty()) continue;
        if (cull_closed) {
            if (meshes_[i].closed)
                glEnable(GL_CULL_FACE);
            else
                glDisable(GL_CULL_FACE);
        }
        upload_palette(palette, palettes.meshes[i]);
        meshes_[i].mesh.draw();
    }
    if (cull_closed) {
        glDisable(GL_CULL_FACE);
        glCullFace(GL_BACK);
    }
}

void SkinnedModel::set_lit_defines(const ShaderLibrary& shaders, Api api, const std::string& lit_defines) {
    lit_ = build_program(shaders, api, {"skinned.vert", "lit.frag", defines_ + lit_defines});
    palette_location_ = lit_.uniform("uPalette");
}

void SkinnedModel::draw(const ModelPalettes& palettes, const glm::mat4& world, const glm::mat4& view,
                        const glm::mat4& projection, const Light& light) const {
    lit_.use();
    glUniformMatrix4fv(lit_.uniform("uModel"), 1, GL_FALSE, glm::value_ptr(world));
    glUniformMatrix4fv(lit_.uniform("uView"), 1, GL_FALSE, glm::value_ptr(view));
    glUniformMatrix4fv(lit_.uniform("uProjection"), 1, GL_FALSE, glm::value_ptr(projection));
    const glm::vec3 light_view = glm::vec3(view * glm::vec4(light.position, 1.0f));
    glUniform3fv(lit_.uniform("uLightPosViewSpace"), 1, glm::value_ptr(light_view));
    glUniform1f(lit_.uniform("uAmbient"), light.ambient);
    glUniform1f(lit_.uniform("uDiffuse"), light.diffuse);
    glUniform1f(lit_.uniform("uSpecular"), light.specular);
    glUniform1f(lit_.uniform("uShininess"), light.shininess);
    glUniform3f(lit_.uniform("uEmissive"), 0.0f, 0.0f, 0.0f);
    glUniform1i(lit_.uniform("uTexture"), 0);
    for (std::size_t i = 0; i < meshes_.size(); ++i) {
        const auto& part = meshes_[i];
        glUniform4fv(lit_.uniform("uColor"), 1, glm::value_ptr(part.base_color));
        glUniform1i(lit_.uniform("uUseTexture"), part.texture >= 0 ? 1 : 0);
        if (part.texture >= 0) textures_[std::size_t(part.texture)].bind(0);
        upload_palette(palette_location_, palettes.meshes[i]);
        part.mesh.draw();
    }
}

std::vector<glm::vec3> SkinnedModel::capture_positions(const ModelPalettes& palettes, std::size_t mesh) const {
    const auto& source = model_->meshes.at(mesh);
    const auto count = GLsizei(source.vertex_count());
    std::vector<glm::vec3> positions(source.vertex_count());
    if (count == 0) return positions;
    BufferHandle feedback = make_buffer();
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, feedback.get());
    glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, GLsizeiptr(positions.size() * sizeof(glm::vec3)), nullptr, GL_STATIC_READ);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, feedback.get());
    capture_.use();
    const glm::mat4 identity(1.0f);
    glUniformMatrix4fv(capture_.uniform("uModel"), 1, GL_FALSE, glm::value_ptr(identity));
    glUniformMatrix4fv(capture_.uniform("uView"), 1, GL_FALSE, glm::value_ptr(identity));
    glUniformMatrix4fv(capture_.uniform("uProjection"), 1, GL_FALSE, glm::value_ptr(identity));
    upload_palette(capture_.uniform("uPalette"), palettes.meshes[mesh]);
    // One point per vertex, in vertex order, nothing rasterized.
    glEnable(GL_RASTERIZER_DISCARD);
    glBindVertexArray(meshes_[mesh].mesh.vertex_array());
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, count);
    glEndTransformFeedback();
    glBindVertexArray(0);
    glDisable(GL_RASTERIZER_DISCARD);
    const void* mapped = glMapBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                                          GLsizeiptr(positions.size() * sizeof(glm::vec3)), GL_MAP_READ_BIT);
    if (mapped) std::memcpy(positions.data(), mapped, positions.size() * sizeof(glm::vec3));
    glUnmapBuffer(GL_TRANSFORM_FEEDBACK_BUFFER);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
    if (!mapped) throw Error("skinning: transform feedback buffer could not be read");
    return positions;
}

SkeletonLines::SkeletonLines(Context& context, const ShaderLibrary& shaders, const animation::Skeleton& skeleton)
    : skeleton_(&skeleton),
      program_(build_program(shaders, context.api(), {"line.vert", "color.frag"})),
      vao_(make_vertex_array()),
      buffer_(make_buffer()) {
    points_.reserve(skeleton.size() * 2);
    glBindVertexArray(vao_.get());
    glBindBuffer(GL_ARRAY_BUFFER, buffer_.get());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(skeleton.size() * 2 * sizeof(glm::vec3)), nullptr, GL_STREAM_DRAW);
    glEnableVertexAttribArray(attribute::position);
    glVertexAttribPointer(attribute::position, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void SkeletonLines::draw(std::span<const glm::mat4> joint_models, const glm::mat4& world,
                         const glm::mat4& view_projection, glm::vec4 color) {
    points_.clear();
    for (std::size_t j = 0; j < skeleton_->size(); ++j) {
        const auto parent = skeleton_->parent(j);
        if (parent < 0) continue;
        points_.push_back(glm::vec3(world * joint_models[std::size_t(parent)][3]));
        points_.push_back(glm::vec3(world * joint_models[j][3]));
    }
    if (points_.empty()) return;
    glBindBuffer(GL_ARRAY_BUFFER, buffer_.get());
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(points_.size() * sizeof(glm::vec3)), points_.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    program_.use();
    glUniformMatrix4fv(program_.uniform("uViewProjection"), 1, GL_FALSE, glm::value_ptr(view_projection));
    glUniform4fv(program_.uniform("uColor"), 1, glm::value_ptr(color));
    const GLboolean depth = glIsEnabled(GL_DEPTH_TEST);
    glDisable(GL_DEPTH_TEST);
    glBindVertexArray(vao_.get());
    glDrawArrays(GL_LINES, 0, GLsizei(points_.size()));
    glBindVertexArray(0);
    if (depth) glEnable(GL_DEPTH_TEST);
}

}  // namespace sinew::engine
