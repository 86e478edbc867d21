#pragma once
// Move-only RAII handles for GL objects. Each owns one name and deletes it on destruction;
// they must be destroyed while their context is current (the caller's context owns them).
//
// Public headers include no GL loader: GL names are std::uint32_t (GLuint), locations
// std::int32_t (GLint), enums std::uint32_t (GLenum), so a game that loads GL with glad, GLEW
// or libepoxy includes sinew's headers beside its own. libepoxy stays inside sinew's sources.
#include <cstdint>
#include <utility>

namespace sinew::engine {

namespace gl_delete {
void buffer(std::uint32_t name);
void vertex_array(std::uint32_t name);
void texture(std::uint32_t name);
void framebuffer(std::uint32_t name);
void renderbuffer(std::uint32_t name);
void program(std::uint32_t name);
void shader(std::uint32_t name);
}  // namespace gl_delete

template <void (*Delete)(std::uint32_t)>
class GlHandle {
public:
    GlHandle() = default;
    explicit GlHandle(std::uint32_t name) : name_(name) {}
    GlHandle(GlHandle&& other) noexcept : name_(std::exchange(other.name_, 0)) {}
    GlHandle& operator=(GlHandle&& other) noexcept {
        if (this != &other) {
            reset();
            name_ = std::exchange(other.name_, 0);
        }
        return *this;
    }
    GlHandle(const GlHandle&) = delete;
    GlHandle& operator=(const GlHandle&) = delete;
    ~GlHandle() { reset(); }

    std::uint32_t get() const { return name_; }
    explicit operator bool() const { return name_ != 0; }
    void reset() {
        if (name_) Delete(name_);
        name_ = 0;
    }

private:
    std::uint32_t name_ = 0;
};

using BufferHandle = GlHandle<gl_delete::buffer>;
using VertexArrayHandle = GlHandle<gl_delete::vertex_array>;
using TextureHandle = GlHandle<gl_delete::texture>;
using FramebufferHandle = GlHandle<gl_delete::framebuffer>;
using RenderbufferHandle = GlHandle<gl_delete::renderbuffer>;
using ProgramHandle = GlHandle<gl_delete::program>;
using ShaderHandle = GlHandle<gl_delete::shader>;

BufferHandle make_buffer();
VertexArrayHandle make_vertex_array();
TextureHandle make_texture();
FramebufferHandle make_framebuffer();
RenderbufferHandle make_renderbuffer();

}  // namespace sinew::engine
