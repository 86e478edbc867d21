#pragma once
// CPU skinning: 1 to 8 joints and weights per vertex, linear blend or dual quaternions.
// It is the reference the GPU path is checked against.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_precision.hpp>
#include <sinew/animation/palette.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

namespace sinew::animation {

enum class SkinningMethod : std::uint8_t {
    linear,           // p' = (sum w_i M_i) p
    dual_quaternion,  // p' = D(sum w_i S_i p): each palette matrix as a scale S_i along the
                      // bind-space axes, then a rigid motion; the rigid parts blended as dual
                      // quaternions D, the scales linearly (see DualQuat for what is dropped)
};

// An affine palette matrix for dual-quaternion skinning: p' = R (scale * p) + t, a per-axis
// scale in bind space and then a rigid motion, real part the rotation R, dual part
// 0.5 * (0, t) * real. From a matrix A = [M | t] by Gram-Schmidt, M = R U with U upper
// triangular: scale is U's diagonal (column lengths, the last one signed, so a mirror is a
// negative z scale), U's off-diagonal (shear, and a non-uniform scale along axes other than
// the bind pose's) is dropped. Exact when M's columns are orthogonal: any rotation times a
// uniform scale, or a scale along the bind axes. A zero column (a joint scaled to nothing)
// gives scale 0 there and a rotation that keeps the other columns.
struct DualQuat {
    glm::quat real{1.0f, 0.0f, 0.0f, 0.0f};
    glm::quat dual{0.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
};

// One palette matrix as a DualQuat (above). No allocation, no throw.
DualQuat to_dual_quaternion(const glm::mat4& affine);
// Each palette matrix as a DualQuat; out.size() must be >= palette.size(). No allocation, no throw.
bool to_dual_quaternions(std::span<const glm::mat4> palette, std::span<DualQuat> out);
// The affine matrix a DualQuat stands for: R * diag(scale), then t.
glm::mat4 to_matrix(const DualQuat& dq);
// The GPU's 3 vec4 for a joint under dual-quaternion skinning (skinning.glsl with
// SINEW_SKINNING_DQ): real (x, y, z, w), dual (x, y, z, w), (scale, 0); and back.
AffineRows to_rows(const DualQuat& dq);
DualQuat dual_quat_from_rows(const AffineRows& rows);

// Vertex data for SkinningJob::streams: any number of influences from 1 to 8 and interleaved
// buffers. Each stream is a pointer to the first vertex's element and a stride in bytes from
// one vertex to the next (0: tightly packed, the element's own size; any other stride must
// be at least the element's size). Elements: `influences` std::uint16_t slots, `influences`
// float weights, positions and normals 3 floats, tangents 4 floats (xyz, then w the
// handedness, +1 or -1). Normals and tangents are optional (tangents need normals); outputs
// have the same layout rules and may be the inputs' memory (in place).
struct SkinningStreams {
    std::size_t vertex_count = 0;
    int influences = 4;  // 1..8 per vertex
    const std::uint16_t* joint_slots = nullptr;
    std::size_t joint_slots_stride = 0;
    const float* weights = nullptr;
    std::size_t weights_stride = 0;
    const float* positions = nullptr;
    std::size_t positions_stride = 0;
    const float* normals = nullptr;  // optional
    std::size_t normals_stride = 0;
    const float* tangents = nullptr;  // optional, needs normals
    std::size_t tangents_stride = 0;
    float* out_positions = nullptr;
    std::size_t out_positions_stride = 0;
    float* out_normals = nullptr;  // needed with normals
    std::size_t out_normals_stride = 0;
    float* out_tangents = nullptr;  // needed with tangents
    std::size_t out_tangents_stride = 0;
};

// Skins positions, and normals when there are normals, and tangents when there are tangents.
// Weights must sum to 1, slots index the palette. Linear: normals go through the inverse
// transpose of the blended matrix (its cofactor, sign-corrected; exact for any scale),
// tangents through the blended 3x3 like positions; a blend that mirrors (negative
// determinant) flips each tangent's handedness w, so that w * cross(normal, tangent) still
// points along the skinned bitangent. Dual quaternion: the quaternions are flipped to the
// hemisphere of the first slot's (the short way round), blended and divided by the blended
// real part's length; the scales are blended with the weights; positions scaled then moved,
// normals through the blended scale's cofactor then the rotation, tangents through the scale
// and the rotation (handedness flipped where the blended scale mirrors). Normals and tangents
// come out unit length to 1e-6, or 0 for a degenerate blend (linear: one whose squared length
// is not a normal float, e.g. a joint scaled below about 1e-10). Slots out of range are
// clamped to the last entry by run() (validate() reports them). Outputs may be the inputs'
// memory (in place). Linear runs 4 vertices at a time, 8 where the CPU has AVX2 and FMA, 16
// where it has AVX-512 (picked at run time, see isa.hpp; the results agree to float
// rounding, and to the bit between layouts at one level); it may copy a palette of up to
// 128 slots to 8 KiB of stack. No allocation, no throw.
//
// Two ways to describe the vertices. The span members are the common layout (4 influences,
// packed glm arrays, what Model meshes hold); when `streams.positions` is set, the spans other
// than the palettes are ignored and `streams` describes the vertices (1 to 8 influences,
// strides, tangents). The packed 4-influence layout without tangents is the fastest; the
// positions-only path (no normals) is cheaper still.
struct SkinningJob {
    SkinningMethod method = SkinningMethod::linear;
    std::span<const glm::mat4> palette;            // linear: per palette slot (PaletteJob)
    std::span<const DualQuat> dual_quaternions;    // dual_quaternion: per palette slot
    std::span<const glm::u16vec4> joint_slots;     // per vertex
    std::span<const glm::vec4> weights;            // per vertex
    std::span<const glm::vec3> positions;          // per vertex, in
    std::span<const glm::vec3> normals;            // per vertex, in (optional)
    std::span<glm::vec3> out_positions;            // per vertex
    std::span<glm::vec3> out_normals;              // per vertex, needed with normals
    SkinningStreams streams{};                     // the general layout, used when its positions are set

    // What is wrong with the input, or nullptr: no palette for the method, spans too short,
    // an influence count outside 1..8, a stride smaller than its element, a missing stream
    // (output, normals with tangents), a slot outside the palette (reads every slot).
    const char* problem() const;
    bool validate() const { return problem() == nullptr; }
    // false (outputs untouched) on any problem but slots out of range (those are clamped).
    bool run() const;
};
}  // namespace sinew::animation
