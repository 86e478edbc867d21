#pragma once
// A sinew::animation::Model on the GPU: one vertex array per skinned mesh (position, normal,
// UV, 4 joint indices as integer attributes, 4 weights), its material (base color and texture),
// and the programs that draw it. The palette is uploaded once per draw as one uniform array of
// affine 3x4 rows (48 bytes a joint) with a single glUniform4fv.
//
// The model does not animate itself: the caller samples and blends poses, runs local-to-model
// and gives the model-space joint matrices to compute_palettes(); one ModelPalettes per
// character, so many characters share one SkinnedModel.
#include <sinew/animation/model.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/engine/texture.hpp>

#include <glm/glm.hpp>

#include <span>
#include <vector>

namespace sinew::engine {

struct SkinnedVertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
    glm::u16vec4 joints;  // palette slots
    glm::vec4 weights;
};

Mesh upload_skinned(const animation::SkinnedMesh& mesh);

// How many joints one draw's palette may hold in the current context: the vertex stage's
// uniform vectors (GL_MAX_VERTEX_UNIFORM_COMPONENTS / 4) less `reserved_vectors` for the
// other uniforms, 3 vectors a joint. Import splits meshes to this (import::Options).
int palette_capacity(int reserved_vectors = 16);

// One glUniform4fv for the whole palette.
void upload_palette(GLint location, std::span<const animation::AffineRows> rows);

// Per character: the palette of every mesh, sized once, refilled every frame.
struct ModelPalettes {
    std::vector<std::vector<animation::AffineRows>> meshes;
    std::size_t bytes() const;
};
ModelPalettes make_palettes(const animation::Model& model);
// From model-space joint matrices (LocalToModelJob's output). No allocation.
void compute_palettes(const animation::Model& model, std::span<const glm::mat4> joint_models, ModelPalettes& out);

struct Light {
    glm::vec3 position{4.0f, 8.0f, 6.0f};  // world space; a far point acts as the sun
    float ambient = 0.25f;
    float diffuse = 0.8f;
    float specular = 0.25f;
    float shininess = 40.0f;
};

class SkinnedModel {
public:
    // Builds the meshes, loads the textures (a missing one logs a warning naming the file and
    // falls back to the material's base color) and compiles the programs for this model's
    // largest palette. Throws sinew::Error when the palette does not fit the context.
    // lit_defines go before the lit pass's sources, e.g. "#define SINEW_SHADOWS 1\n".
    SkinnedModel(Context& context, const ShaderLibrary& shaders, const animation::Model& model,
                 const std::string& lit_defines = {});

    // The lit pass (Phong from the handbook) for one character placed by `world`.
    void draw(const ModelPalettes& palettes, const glm::mat4& world, const glm::mat4& view,
              const glm::mat4& projection, const Light& light) const;
    // Draws every mesh with `program` after uploading each mesh's palette to uPalette and
    // setting uModel: the hook the depth passes use. With cull_closed, the back faces of the
    // meshes that enclose a volume (animation::encloses_volume) are culled (front faces
    // counter-clockwise, flipped when `world` mirrors): a depth pass gets the same map for half
    // the rasterizing. Then it leaves face culling off (GL_BACK, GL_CCW); shadows' depth pass
    // restores the caller's culling state when it ends.
    void draw_with(const Program& program, const ModelPalettes& palettes, const glm::mat4& world,
                   bool cull_closed = false) const;
    // Does mesh i enclose a volume (animation::encloses_volume)?
    bool closed(std::size_t mesh) const { return meshes_[mesh].closed; }

    // The GPU's skinned positions of one mesh in model space (before `world`), captured from
    // the vertex stage by transform feedback: what the tests compare with the CPU reference.
    // Needs a complete draw framebuffer bound (headless contexts have no default one).
    std::vector<glm::vec3> capture_positions(const ModelPalettes& palettes, std::size_t mesh) const;

    const Program& lit_program() const { return lit_; }
    // Rebuilds the lit pass with other defines (a different shadow kernel, say).
    void set_lit_defines(const ShaderLibrary& shaders, Api api, const std::string& lit_defines);
    // shadows' depth pass (shadow_depth.vert with SINEW_SKINNED) sized for this model's palette:
    // set uLightViewProj, then draw_with(depth_program(), ...).
    const Program& depth_program() const { return depth_; }
    std::size_t mesh_count() const { return meshes_.size(); }
    int max_joints() const { return max_joints_; }
    // `#define SINEW_MAX_JOINTS n` for other programs that skin this model.
    const std::string& skinning_defines() const { return defines_; }

private:
    struct Part {
        Mesh mesh;
        glm::vec4 base_color{1.0f};
        int texture = -1;  // index into textures_
        bool closed = false;
    };
    const animation::Model* model_;
    std::vector<Part> meshes_;
    std::vector<Texture> textures_;
    int max_joints_ = 1;
    std::string defines_;
    Program lit_;
    Program capture_;
    Program depth_;
    GLint palette_location_ = -1;
};

// Lines from every joint to its parent, drawn over the frame (no depth test).
class SkeletonLines {
public:
    SkeletonLines(Context& context, const ShaderLibrary& shaders, const animation::Skeleton& skeleton);
    void draw(std::span<const glm::mat4> joint_models, const glm::mat4& world, const glm::mat4& view_projection,
              glm::vec4 color = {1.0f, 0.9f, 0.2f, 1.0f});

private:
    const animation::Skeleton* skeleton_;
    Program program_;
    VertexArrayHandle vao_;
    BufferHandle buffer_;
    std::vector<glm::vec3> points_;
};

}  // namespace sinew::engine
