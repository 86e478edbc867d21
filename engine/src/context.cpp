#include <sinew/animation/error.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/gl.hpp>

#include <epoxy/gl.h>
#include <dlfcn.h>

#include <cstdio>
#include <string>

namespace sinew::engine {

Api parse_api(std::string_view text) {
    if (text == "gl33") return Api::gl33;
    if (text == "gles30") return Api::gles30;
    throw Error("--api: '" + std::string(text) + "' is not gl33 or gles30");
}

std::string_view api_name(Api api) { return api == Api::gl33 ? "gl33" : "gles30"; }

Context::Context(Api api, LogSink log) : api_(api), log_(std::move(log)) {}
Context::~Context() = default;

void Context::log(std::string_view line) const {
    if (log_)
        log_(line);
    else
        std::fprintf(stderr, "%.*s\n", int(line.size()), line.data());
}

void Context::framebuffer_size(int& width, int& height) const { width = height = 0; }

namespace {

const char* gl_error_name(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
        default: return "unknown GL error";
    }
}

void GLAPIENTRY debug_callback(GLenum source, GLenum type, GLuint, GLenum severity, GLsizei length, const GLchar* message,
                               const void* user) {
    auto* context = static_cast<Context*>(const_cast<void*>(user));
    // Compile and link failures reach the caller as sinew::Error with file and line already.
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION || source == GL_DEBUG_SOURCE_SHADER_COMPILER) return;
    const bool error = type == GL_DEBUG_TYPE_ERROR;
    std::string line = error ? "gl error: " : "gl: ";
    line.append(message, length < 0 ? std::char_traits<char>::length(message) : std::size_t(length));
    if (error) context->note_error();
    context->log(line);
}

}  // namespace

int Context::check_errors(std::string_view where) {
    for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
        ++errors_;
        log("gl error: " + std::string(gl_error_name(e)) + " at " + std::string(where));
    }
    return errors_;
}

std::string Context::description() const {
    auto text = [](GLenum name) {
        auto s = reinterpret_cast<const char*>(glGetString(name));
        return std::string(s ? s : "?");
    };
    return text(GL_RENDERER) + " | " + text(GL_VERSION);
}

bool Context::install_debug_output() {
    // KHR_debug is core in GL 4.3 and an extension on GL 3.3 / GLES 3.0 (Mesa has it);
    // without it, errors are found by check_errors() through glGetError.
    if (!epoxy_has_gl_extension("GL_KHR_debug")) return false;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debug_callback, this);
    return true;
}

namespace {

bool has_current_context() {
    const auto current = [](const char* library, const char* function) {
        void* handle = dlopen(library, RTLD_LAZY | RTLD_NOLOAD);
        if (!handle) return false;
        using GetCurrent = void* (*)();
        const auto get = reinterpret_cast<GetCurrent>(dlsym(handle, function));
        const bool found = get && get() != nullptr;
        dlclose(handle);
        return found;
    };
    return current("libEGL.so.1", "eglGetCurrentContext") || current("libGLX.so.0", "glXGetCurrentContext") ||
           current("libGL.so.1", "glXGetCurrentContext");
}

class AdoptedContext final : public Context {
public:
    explicit AdoptedContext(const AdoptDesc& desc) : Context(desc.api, desc.log) {
        // Asking GL anything without a current context is undefined: ask EGL and GLX first,
        // through whichever of them the process has loaded (a current context loaded it).
        if (!has_current_context() || epoxy_gl_version() == 0)
            throw Error("context: no GL context is current on this thread");
        if (epoxy_is_desktop_gl() != (desc.api == Api::gl33))
            throw Error(std::string("context: the current context is ") + (epoxy_is_desktop_gl() ? "desktop GL" : "GLES") +
                        ", not " + std::string(api_name(desc.api)));
        if (desc.debug_output && epoxy_has_gl_extension("GL_KHR_debug")) {
            // The game's debug output, put back in the destructor: its callback must not keep
            // a pointer to this object once it is gone.
            glGetPointerv(GL_DEBUG_CALLBACK_FUNCTION, &saved_callback_);
            glGetPointerv(GL_DEBUG_CALLBACK_USER_PARAM, &saved_user_);
            saved_output_ = glIsEnabled(GL_DEBUG_OUTPUT);
            saved_synchronous_ = glIsEnabled(GL_DEBUG_OUTPUT_SYNCHRONOUS);
            restore_debug_ = install_debug_output();
        }
    }
    ~AdoptedContext() override {
        if (!restore_debug_) return;
        glDebugMessageCallback(reinterpret_cast<GLDEBUGPROC>(saved_callback_), saved_user_);
        if (saved_output_) glEnable(GL_DEBUG_OUTPUT); else glDisable(GL_DEBUG_OUTPUT);
        if (saved_synchronous_) glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS); else glDisable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    }
    bool headless() const override { return true; }
    void make_current() override {}

private:
    bool restore_debug_ = false;
    void* saved_callback_ = nullptr;
    void* saved_user_ = nullptr;
    bool saved_output_ = false, saved_synchronous_ = false;
};

}  // namespace

std::unique_ptr<Context> adopt_current_context(const AdoptDesc& desc) { return std::make_unique<AdoptedContext>(desc); }

namespace {

template <class Handle, class Generate>
Handle generate(Generate gen) {
    GLuint name = 0;
    gen(1, &name);
    return Handle(name);
}

}  // namespace

namespace gl_delete {
void buffer(std::uint32_t n) { glDeleteBuffers(1, &n); }
void vertex_array(std::uint32_t n) { glDeleteVertexArrays(1, &n); }
void texture(std::uint32_t n) { glDeleteTextures(1, &n); }
void framebuffer(std::uint32_t n) { glDeleteFramebuffers(1, &n); }
void renderbuffer(std::uint32_t n) { glDeleteRenderbuffers(1, &n); }
void program(std::uint32_t n) { glDeleteProgram(n); }
void shader(std::uint32_t n) { glDeleteShader(n); }
}  // namespace gl_delete

BufferHandle make_buffer() { return generate<BufferHandle>(glGenBuffers); }
VertexArrayHandle make_vertex_array() { return generate<VertexArrayHandle>(glGenVertexArrays); }
TextureHandle make_texture() { return generate<TextureHandle>(glGenTextures); }
FramebufferHandle make_framebuffer() { return generate<FramebufferHandle>(glGenFramebuffers); }
RenderbufferHandle make_renderbuffer() { return generate<RenderbufferHandle>(glGenRenderbuffers); }

}  // namespace sinew::engine
