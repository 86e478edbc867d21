#pragma once
// A Model as bytes: what the isolated importer sends from its child process, and a cache format.
//
// Layout (little-endian, version 1): "SINEWMDL", u32 version, u64 payload size, u64 FNV-1a
// of the payload, then the payload: source, skeleton (names, parents, rest T/R/S, inverse
// binds), clips (name, duration, per joint T/R/S: interpolation, keys, times, values with
// cubic tangents), meshes (every SkinnedMesh array), materials, embedded textures, warnings.
// Strings and arrays are a u32 count and their elements. Reading checks everything: the
// header, the checksum, every count against the bytes left, and the model's own invariants
// (parents first, keys sorted and finite, indices and slots in range, weights finite).
#include <sinew/animation/model.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sinew::animation {

inline constexpr std::uint32_t model_binary_version = 2;  // 2: the wide influences

std::vector<std::uint8_t> to_bytes(const Model& model);

// Throws sinew::Error "WHERE: model data: what" (e.g. "checksum mismatch", "version 3, this
// build reads 2", "mesh 0 index 7 is past its 3 vertices").
Model model_from_bytes(std::span<const std::uint8_t> bytes, const std::string& where);

}  // namespace sinew::animation
