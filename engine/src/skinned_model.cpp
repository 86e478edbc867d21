#include <sinew/animation/bounds.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/engine/skinned_model.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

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

void upload_palette(std::int32_t location, std::span<const animation::AffineRows> rows) {
    glUniform4fv(location, GLsizei(rows.size() * 3), glm::value_ptr(rows.front().rows[0]));
}

std::size_t ModelPalettes::bytes() const {
    std::size_t total = 0;
    for (const auto& m : meshes) total += m.size() * sizeof(animation::AffineRows);
    return total;
}

ModelPalettes make_palettes(const animation::Model& model, animation::SkinningMethod method) {
    ModelPalettes p;
    p.method = method;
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
        if (out.method == animation::SkinningMethod::dual_quaternion)
            for (auto& rows : out.meshes[i]) rows = animation::to_rows(animation::to_dual_quaternion(animation::from_rows(rows)));
    }
}

std::string skinning_defines(int max_joints, animation::SkinningMethod method) {
    return "#define SINEW_MAX_JOINTS " + std::to_string(max_joints) + "\n" +
           (method == animation::SkinningMethod::dual_quaternion ? "#define SINEW_SKINNING_DQ 1\n" : "");
}

namespace {

const char* method_name(animation::SkinningMethod method) {
    return method == animation::SkinningMethod::linear ? "linear" : "dual-quaternion";
}

}  // namespace

SkinnedModel::SkinnedModel(Context& context, const animation::Model& model, animation::SkinningMethod method)
    : model_(&model), method_(method) {
    for (const auto& mesh : model.meshes) max_joints_ = std::max(max_joints_, int(mesh.joints.size()));
    const int capacity = palette_capacity();
    if (max_joints_ > capacity)
        throw Error("skinning: " + model.source + ": a mesh needs " + std::to_string(max_joints_) +
                    " joints in one draw, this context holds " + std::to_string(capacity) +
                    " (import with a palette limit to split it)");
    defines_ = engine::skinning_defines(max_joints_, method_);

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
    // textures_ is complete: pointers into it stay valid.
    for (const auto& mesh : model.meshes) {
        Part part{upload_skinned(mesh), glm::vec4(0.8f, 0.8f, 0.8f, 1.0f), nullptr,
                  animation::encloses_volume(mesh.positions, mesh.indices), animation::slot_bounds(mesh)};
        if (mesh.material >= 0 && std::size_t(mesh.material) < model.materials.size()) {
            part.base_color = model.materials[std::size_t(mesh.material)].base_color;
            const int t = material_texture[std::size_t(mesh.material)];
            if (t >= 0) part.texture = &textures_[std::size_t(t)];
        }
        meshes_.push_back(std::move(part));
    }
}

SkinningUniforms::SkinningUniforms(const Program& program)
    : palette(program.uniform("uPalette")), model(program.uniform("uModel")) {}

void SkinnedModel::check(const ModelPalettes& palettes) const {
    if (palettes.method != method_)
        throw Error("skinning: " + model_->source + ": palettes made for " + method_name(palettes.method) +
                    " skinning, the model draws with " + method_name(method_) + " (make_palettes(model, method))");
    bool fits = palettes.meshes.size() == meshes_.size();
    for (std::size_t i = 0; fits && i < meshes_.size(); ++i)
        fits = palettes.meshes[i].size() == model_->meshes[i].joints.size();
    if (!fits) throw Error("skinning: " + model_->source + ": the palettes were made for another model");
}

int SkinnedModel::draw_with(const SkinningUniforms& uniforms, const ModelPalettes& palettes, const glm::mat4& world,
                            bool cull_closed) const {
    check(palettes);
    glUniformMatrix4fv(uniforms.model, 1, GL_FALSE, glm::value_ptr(world));
    int drawn = 0;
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
        upload_palette(uniforms.palette, palettes.meshes[i]);
        meshes_[i].mesh.draw();
        ++drawn;
    }
    if (cull_closed) {
        glDisable(GL_CULL_FACE);
        glCullFace(GL_BACK);
    }
    return drawn;
}

}  // namespace sinew::engine
