#pragma once
// Lightmap files through OpenImageIO: the float EXR (channels R, G, B light, AO ambient
// occlusion, SunVisibility of the first directional light) and an 8-bit PNG preview (light
// times exposure, clamped). Both are written to temporary files in the target folder and
// renamed, so a failure leaves no half-written file.
#include <sinew/lightmap/bake.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>

namespace sinew::lightmap {

// 8-bit RGBA of light * exposure clamped to 0..1, rows top to bottom.
std::vector<std::uint8_t> preview_rgba8(const Lightmap& map, float exposure = 1.0f);

// DIR/NAME.exr and DIR/NAME.png; the hash (scene_hash or bake_hash) is stored in the EXR as
// "sinew:scene_hash".
// Throws sinew::Error naming the folder when it cannot be created or written.
void write_lightmap(const Lightmap& map, const std::filesystem::path& folder, const std::string& name,
                    std::uint64_t scene_hash, float exposure = 1.0f);

// Reads an EXR written so back into map.light, ao and sun_visibility when it exists, has the
// atlas's size and carries this hash; false otherwise (a stale or missing cache).
bool read_cached_lightmap(Lightmap& map, const std::filesystem::path& exr, std::uint64_t scene_hash);

}  // namespace sinew::lightmap
