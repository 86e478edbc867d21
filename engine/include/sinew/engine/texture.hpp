#pragma once
// 2D RGBA8 textures from Images or files (through OpenImageIO). The image's first (top) row is
// at v = 0, as in glTF; files authored with v = 0 at the bottom are flipped at import.
#include <sinew/engine/gl.hpp>
#include <sinew/engine/image.hpp>

#include <cstdint>
#include <filesystem>

namespace sinew::engine {

// GL's own values, so a game may equally pass GL_CLAMP_TO_EDGE and the like from its loader.
namespace texture_param {
constexpr std::uint32_t repeat = 0x2901, clamp_to_edge = 0x812F, mirrored_repeat = 0x8370;
constexpr std::uint32_t nearest = 0x2600, linear = 0x2601, linear_mipmap_linear = 0x2703;
}  // namespace texture_param

struct TextureDesc {
    std::uint32_t wrap = texture_param::repeat;  // repeat, clamp_to_edge, mirrored_repeat
    std::uint32_t min_filter = texture_param::linear_mipmap_linear;
    std::uint32_t mag_filter = texture_param::linear;
    bool mipmaps = true;
};

class Texture {
public:
    Texture() = default;
    // Throws sinew::Error for an image whose pixels do not match its size, or one past the
    // GL's largest texture.
    Texture(const Image& image, const TextureDesc& desc = {});

    void bind(int unit) const;
    std::uint32_t id() const { return handle_.get(); }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    TextureHandle handle_;
    int width_ = 0, height_ = 0;
};

// Throws sinew::Error naming the file when it cannot be read.
Texture load_texture(const std::filesystem::path& path, const TextureDesc& desc = {});

}  // namespace sinew::engine
