#pragma once
// An offscreen render target: RGBA8 color texture and a 24-bit depth renderbuffer. Headless
// contexts have no default framebuffer, so every headless frame is drawn into one of these.
#include <sinew/engine/gl.hpp>
#include <sinew/engine/image.hpp>

namespace sinew::engine {

class RenderTarget {
public:
    RenderTarget() = default;
    // Throws sinew::Error for a size outside 1..the GL's largest texture and renderbuffer, or an
    // incomplete FBO.
    RenderTarget(int width, int height);

    void bind() const;  // binds it for drawing and sets the viewport
    Image read() const;  // the color attachment, rows top to bottom, alpha set opaque
    int width() const { return width_; }
    int height() const { return height_; }
    std::uint32_t color_texture() const { return color_.get(); }
    std::uint32_t framebuffer() const { return framebuffer_.get(); }

private:
    FramebufferHandle framebuffer_;
    TextureHandle color_;
    RenderbufferHandle depth_;
    int width_ = 0, height_ = 0;
};

// Reads the bound read framebuffer's color (RGBA8), flipping GL's bottom-up rows.
Image read_pixels(int width, int height);

}  // namespace sinew::engine
