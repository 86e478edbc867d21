#pragma once
// Move-only RAII handles for GL objects. Each owns one name and deletes it on destruction;
// they must be destroyed while their context is current (the caller's context owns them).
#include <epoxy/gl.h>

#include <utility>

namespace sinew::engine {

template <void (*Delete)(GLuint)>
class GlHandle {
public:
    GlHandle() = default;
    explicit GlHandle(GLuint name) : name_(name) {}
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

    GLuint get() const { return name_; }
    explicit operator bool() const { return name_ != 0; }
    void reset() {
        if (name_) Delete(name_);
        name_ = 0;
    }

private:
    GLuint name_ = 0;
};

namespace gl_delete {
inline void buffer(GLuint n) { glDeleteBuffers(1, &n); }
inline void vertex_array(GLuint n) { glDeleteVertexArrays(1, &n); }
inline void texture(GLuint n) { glDeleteTextures(1, &n); }
inline void framebuffer(GLuint n) { glDeleteFramebuffers(1, &n); }
inline void renderbuffer(GLuint n) { glDeleteRenderbuffers(1, &n); }
inline void program(GLuint n) { glDeleteProgram(n); }
inline void shader(GLuint n) { glDeleteShader(n); }
}  // namespace gl_delete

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
