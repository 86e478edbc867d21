#pragma once
// Lightmap files through OpenImageIO: the float EXR (RGB light, A ambient occlusion) and an
// 8-bit PNG preview (light times exposure, clamped). Both are written to a temporary file in
// the target folder and renamed, so a failure leaves no half-written file.
#include <sinew/lightmap/bake.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>

namespace sinew::lightmap {

// 8-bit RGBA of light * exposure clamped to 0..1, rows top to bottom.
std::vector<std::uint8_t> preview_rgba8(const Lightmap& map, float exposure = 1.0f);

// DIR/NAME.exr and DIR/NAME.png; the scene hash is stored in the EXR as "sinew:scene_hash".
// Throws sinew::Error naming the folder when it cannot be created or written.
void write_lightmap(const Lightmap& map, const std::filesystem::path& folder, const std::string& name,
                    std::uint64_t scene_hash, float exposure = 1.0f);

// Reads DIR/NAME.exr back into map.light and map.ao when it exists, has the atlas's size and
// carries this scene hash; false otherwise (a stale or missing cache).
bool read_cached_lightmap(Lightmap& map, const std::filesystem::path& exr, std::uint64_t scene_hash);

}  // namespace sinew::lightmap
