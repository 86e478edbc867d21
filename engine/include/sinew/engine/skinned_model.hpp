#pragma once
// A sinew::animation::Model on the GPU: one vertex array per skinned mesh (position, normal,
// UV, 4 joint indices as integer attributes, 4 weights) and its material (base color and
// texture). The palette is uploaded once per draw as one uniform array of 3 vec4 a joint
// (48 bytes) with a single glUniform4fv: the affine 3x4 rows for linear blend skinning, or
// (real, dual, scale) for dual quaternions (animation::DualQuat, to_rows), the method chosen
// per SkinnedModel, its palettes made for the same method.
//
// The model does not animate itself: the caller samples and blends poses, runs local-to-model
// and gives the model-space joint matrices to compute_palettes(); one ModelPalettes per
// character, so many characters share one SkinnedModel.
#include <sinew/animation/bounds.hpp>
#include <sinew/animation/model.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/skinning.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/engine/texture.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <string>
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
// other uniforms, 3 vectors a joint. Import splits meshes to this (import::Options). The
// default reserve covers the renderer's lit program at its largest: the matrices (12 vectors),
// 8 cascades' scales, offsets and normal offsets (24), the light space and direction (5) and
// the single shadow light (8) are 49 vectors.
int palette_capacity(int reserved_vectors = 64);

// One glUniform4fv for the whole palette.
void upload_palette(std::int32_t location, std::span<const animation::AffineRows> rows);

// Per character: the palette of every mesh, sized once, refilled every frame. Each slot's
// 3 vec4 are its affine rows (linear) or animation::to_rows of its DualQuat (dual_quaternion).
struct ModelPalettes {
    animation::SkinningMethod method = animation::SkinningMethod::linear;
    std::vector<std::vector<animation::AffineRows>> meshes;
    std::size_t bytes() const;
};
ModelPalettes make_palettes(const animation::Model& model,
                            animation::SkinningMethod method = animation::SkinningMethod::linear);
// From model-space joint matrices (LocalToModelJob's output), for out.method. No allocation.
void compute_palettes(const animation::Model& model, std::span<const glm::mat4> joint_models, ModelPalettes& out);

// `#define SINEW_MAX_JOINTS n`, and `#define SINEW_SKINNING_DQ 1` for dual quaternions: what a
// program including skinning.glsl needs to skin with `max_joints` slots by `method`.
std::string skinning_defines(int max_joints, animation::SkinningMethod method);

// The uniforms draw_with sets in a program that includes skinning.glsl, looked up once.
struct SkinningUniforms {
    SkinningUniforms() = default;
    explicit SkinningUniforms(const Program& program);  // uPalette, uModel
    std::int32_t palette = -1, model = -1;
};

// A model's GPU data: its meshes, textures and materials. It compiles no program: the frame
// renderer (renderer::FrameRenderer) draws it lit and into the shadow cascades, and a game with
// its own shaders draws it through draw_with().
class SkinnedModel {
public:
    // Builds the meshes and loads the textures (a missing one logs a warning naming the file and
    // falls back to the material's base color). Throws sinew::Error when the largest palette
    // does not fit the context (palette_capacity(); 3 vec4 a joint for either method). `method`
    // is how every program drawing it skins (skinning_defines()); its palettes must be made for
    // the same method (make_palettes).
    SkinnedModel(Context& context, const animation::Model& model,
                 animation::SkinningMethod method = animation::SkinningMethod::linear);

    // One mesh as drawn: the material's base color and texture (null when none), whether it
    // encloses a volume (animation::encloses_volume), and per palette slot the bind-pose box of
    // the vertices it moves (animation::slot_bounds: the frame's box comes from the palette).
    struct Part {
        Mesh mesh;
        glm::vec4 base_color{1.0f};
        const Texture* texture = nullptr;
        bool closed = false;
        std::vector<animation::Aabb> slot_bounds;
    };
    std::span<const Part> parts() const { return meshes_; }
    const animation::Model& model() const { return *model_; }

    // Draws every mesh with the bound program (which includes skinning.glsl), setting uModel
    // and uploading each mesh's palette to uPalette: the depth passes, and games with their own
    // shaders. Throws sinew::Error when the palettes do not suit the model (check()). With
    // cull_closed, the back faces of closed meshes are culled (front faces counter-clockwise,
    // flipped when `world` mirrors), then face culling is left off (GL_BACK, GL_CCW). Returns
    // the meshes drawn (those with a palette).
    int draw_with(const SkinningUniforms& uniforms, const ModelPalettes& palettes, const glm::mat4& world,
                  bool cull_closed = false) const;
    // Does mesh i enclose a volume (animation::encloses_volume)?
    bool closed(std::size_t mesh) const { return meshes_[mesh].closed; }
    std::size_t mesh_count() const { return meshes_.size(); }
    int max_joints() const { return max_joints_; }
    animation::SkinningMethod method() const { return method_; }
    // skinning_defines(max_joints(), method()): for programs that skin this model.
    const std::string& skinning_defines() const { return defines_; }
    // Throws sinew::Error (one line) unless `palettes` are this model's (a palette per mesh of
    // its slot count) and were made for its method. O(meshes).
    void check(const ModelPalettes& palettes) const;

private:
    const animation::Model* model_;
    animation::SkinningMethod method_;
    std::vector<Part> meshes_;
    std::vector<Texture> textures_;
    int max_joints_ = 1;
    std::string defines_;
};

}  // namespace sinew::engine
