#pragma once
// The matrix palette a mesh is skinned with: model matrix x inverse bind per palette slot,
// plus normal matrices, plus the compact 3x4 form the GPU path uploads.
#include <glm/glm.hpp>

#include <cstdint>
#include <span>

namespace sinew::animation {

struct SkinnedMesh;

// An affine matrix as its first three rows: rows[r] = (m[0][r], m[1][r], m[2][r], m[3][r]).
// 48 bytes per joint; in GLSL, `vec4 rows[3]` and p' = vec3(dot(rows[0], p), dot(rows[1], p),
// dot(rows[2], p)) with p = vec4(position, 1).
struct AffineRows {
    glm::vec4 rows[3];
};

AffineRows to_rows(const glm::mat4& affine);
glm::mat4 from_rows(const AffineRows& rows);

// palette[s] = models[joints[s]] * inverse_bind[s], written to any of the outputs given:
//  palette[s] as mat4 (what the CPU skinning job takes),
//  rows[s]    = palette[s] as AffineRows (what the GPU path uploads),
//  normals[s] = inverse transpose of palette[s]'s 3x3 (the 3x3 itself when it is a rotation
//               times a uniform scale, the common case, scaled so a rotation stays a rotation).
// Empty outputs are skipped; at least one is needed. No allocation, no throw.
struct PaletteJob {
    std::span<const glm::mat4> models;          // per skeleton joint
    std::span<const std::uint16_t> joints;      // per palette slot: skeleton joint
    std::span<const glm::mat4> inverse_bind;    // per palette slot
    std::span<glm::mat4> palette;               // optional, per palette slot
    std::span<AffineRows> rows;                 // optional, per palette slot
    std::span<glm::mat3> normals;               // optional, per palette slot

    bool validate() const;
    bool run() const;
};

// Normal matrix of an affine matrix's 3x3: inverse transpose, or the matrix itself (divided
// by its uniform scale) when its columns are orthogonal with equal length.
glm::mat3 normal_matrix(const glm::mat4& affine);

}  // namespace sinew::animation
