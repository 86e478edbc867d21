#pragma once
// CPU skinning: 4 joints and 4 weights per vertex, linear blend or dual quaternions.
// It is the reference the GPU path is checked against.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_precision.hpp>

#include <cstdint>
#include <span>

namespace sinew::animation {

enum class SkinningMethod : std::uint8_t {
    linear,           // p' = (sum w_i M_i) p
    dual_quaternion,  // rigid part of each palette matrix as a dual quaternion, blended;
                      // scale and shear of the palette are ignored (rigid skeletons only)
};

// A rigid transform: real part the rotation, dual part 0.5 * (0, t) * real.
struct DualQuat {
    glm::quat real{1.0f, 0.0f, 0.0f, 0.0f};
    glm::quat dual{0.0f, 0.0f, 0.0f, 0.0f};
};

// The rigid part of each affine matrix (rotation from its orthonormalised 3x3, translation).
// No allocation, no throw; out.size() must be >= palette.size().
bool to_dual_quaternions(std::span<const glm::mat4> palette, std::span<DualQuat> out);

// Skins positions, and normals when `normals` is not empty. Weights must sum to 1, slots index
// the palette. Linear: normals go through the inverse transpose of the blended matrix (its
// cofactor, sign-corrected; exact for any scale). Dual quaternion: through the blended
// rotation. Normals come out unit length. Slots out of range are clamped to the last entry
// by run() (validate() reports them). Outputs may be the inputs' memory (in place). Linear
// runs 4 vertices at a time, 8 where the CPU has AVX2 and FMA (picked at run time; the
// results agree to float rounding). No allocation, no throw.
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

    bool validate() const;  // sizes agree and every slot is in range (reads all slots)
    bool run() const;       // checks sizes only
};

}  // namespace sinew::animation
