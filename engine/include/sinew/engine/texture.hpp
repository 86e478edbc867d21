#pragma once
// 2D RGBA8 textures from Images or files (through OpenImageIO). The image's first (top) row is
// at v = 0, as in glTF; files authored with v = 0 at the bottom are flipped at import.
#include <sinew/engine/gl.hpp>
#include <sinew/engine/image.hpp>

#include <filesystem>

namespace sinew::engine {

struct TextureDesc {
    GLenum wrap = GL_REPEAT;  // GL_REPEAT, GL_CLAMP_TO_EDGE, GL_MIRRORED_REPEAT
    GLenum min_filter = GL_LINEAR_MIPMAP_LINEAR;
    GLenum mag_filter = GL_LINEAR;
    bool mipmaps = true;
};

class Texture {
public:
    Texture() = default;
    Texture(const Image& image, const TextureDesc& desc = {});

    void bind(int unit) const;
    GLuint id() const { return handle_.get(); }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    TextureHandle handle_;
    int width_ = 0, height_ = 0;
};

// Throws sinew::Error naming the file when it cannot be read.
Texture load_texture(const std::filesystem::path& path, const TextureDesc& desc = {});

}  // namespace sinew::engine
