#include <sinew/animation/error.hpp>
#include <sinew/engine/texture.hpp>

#include <epoxy/gl.h>

#include <string>

namespace sinew::engine {

static_assert(texture_param::repeat == GL_REPEAT && texture_param::clamp_to_edge == GL_CLAMP_TO_EDGE &&
              texture_param::mirrored_repeat == GL_MIRRORED_REPEAT && texture_param::nearest == GL_NEAREST &&
              texture_param::linear == GL_LINEAR && texture_param::linear_mipmap_linear == GL_LINEAR_MIPMAP_LINEAR);

Texture::Texture(const Image& image, const TextureDesc& desc) : width_(image.width), height_(image.height) {
    // Checked before GL reads the pixels: a short buffer would be read past its end.
    if (image.width < 0 || image.height < 0 ||
        image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
        throw Error("texture: a " + std::to_string(image.width) + "x" + std::to_string(image.height) + " image with " +
                    std::to_string(image.rgba.size()) + " bytes of RGBA (inconsistent)");
    GLint largest = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &largest);
    if (image.width > largest || image.height > largest)
        throw Error("texture: " + std::to_string(image.width) + "x" + std::to_string(image.height) + " is past the GL's " +
                    std::to_string(largest) + " texels a side");
    handle_ = make_texture();
    glBindTexture(GL_TEXTURE_2D, handle_.get());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 image.rgba.data());
    GLenum min_filter = desc.min_filter;
    if (desc.mipmaps)
        glGenerateMipmap(GL_TEXTURE_2D);
    else if (min_filter != GL_NEAREST && min_filter != GL_LINEAR)
        min_filter = GL_LINEAR;  // a mipmapped filter without mipmaps would leave the texture incomplete
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GLint(min_filter));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GLint(desc.mag_filter));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GLint(desc.wrap));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GLint(desc.wrap));
    glBindTexture(GL_TEXTURE_2D, 0);
}

void Texture::bind(int unit) const {
    glActiveTexture(GLenum(GL_TEXTURE0 + unit));
    glBindTexture(GL_TEXTURE_2D, handle_.get());
}

Texture load_texture(const std::filesystem::path& path, const TextureDesc& desc) {
    return Texture(load_image(path), desc);
}

}  // namespace sinew::engine
