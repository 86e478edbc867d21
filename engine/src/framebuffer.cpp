#include <sinew/animation/error.hpp>
#include <sinew/engine/framebuffer.hpp>

#include <epoxy/gl.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace sinew::engine {

RenderTarget::RenderTarget(int width, int height)
    : framebuffer_(make_framebuffer()), color_(make_texture()), depth_(make_renderbuffer()), width_(width),
      height_(height) {
    // Checked before GL sees the size: a negative or too large one is a GL error, not an
    // incomplete framebuffer.
    GLint max_texture = 0, max_renderbuffer = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
    const int largest = std::min(max_texture, max_renderbuffer);
    if (width < 1 || height < 1 || width > largest || height > largest)
        throw Error("framebuffer: render target of " + std::to_string(width) + "x" + std::to_string(height) +
                    " is outside 1.." + std::to_string(largest) + " a side");
    glBindTexture(GL_TEXTURE_2D, color_.get());
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_.get());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_.get(), 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.get());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        char code[16];
        std::snprintf(code, sizeof code, "0x%04X", unsigned(status));
        throw Error("framebuffer: " + std::to_string(width) + "x" + std::to_string(height) +
                    " render target is incomplete (status " + code + ")");
    }
}

void RenderTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
    glViewport(0, 0, width_, height_);
}

Image RenderTarget::read() const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.get());
    Image image = read_pixels(width_, height_);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    // A frame is what the screen would show: the alpha left by blending is not part of it.
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
}

Image read_pixels(int width, int height) {
    Image image(width, height);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    const std::size_t row = std::size_t(width) * 4;
    for (int y = 0; y < height / 2; ++y)
        std::swap_ranges(image.rgba.begin() + std::ptrdiff_t(y * row), image.rgba.begin() + std::ptrdiff_t((y + 1) * row),
                         image.rgba.begin() + std::ptrdiff_t((height - 1 - y) * row));
    return image;
}

}  // namespace sinew::engine
