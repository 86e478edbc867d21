#pragma once
// A GL context behind one interface: the game's own (adopt_current_context), or one that
// sinew::platform made (headless EGL, a GLFW window). OpenGL 3.3 core or OpenGL ES 3.0, chosen
// at run time. The context does not own a loop: the caller draws, calls swap_buffers() and
// poll_events() when and if it likes. The engine itself creates no context and no window.
#include <functional>
#include <memory>
#include <string>
#include <string_view>

struct GLFWwindow;

namespace sinew::engine {

enum class Api { gl33, gles30 };

Api parse_api(std::string_view text);  // "gl33" | "gles30", else throws sinew::Error
std::string_view api_name(Api api);

using LogSink = std::function<void(std::string_view line)>;

struct ContextDesc {
    Api api = Api::gl33;
    int width = 256;   // window size; headless contexts have no default framebuffer
    int height = 256;
    std::string title = "sinew";
    // KHR_debug output into log, errors counted: the contexts sinew::platform makes are sinew's
    // own (adopting a game's context takes an AdoptDesc, where it is off unless asked).
    bool debug = true;
    LogSink log;         // defaults to stderr
    bool visible = true;
};

class Context {
public:
    virtual ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    Api api() const { return api_; }
    bool is_gles() const { return api_ == Api::gles30; }
    virtual bool headless() const = 0;

    virtual void make_current() = 0;
    virtual void swap_buffers() {}
    virtual void poll_events() {}
    virtual bool should_close() const { return false; }
    virtual void framebuffer_size(int& width, int& height) const;
    virtual GLFWwindow* window() const { return nullptr; }

    // GL errors seen so far: debug-output messages of type error plus glGetError results
    // collected by check_errors(). Tests fail when this is not zero.
    int error_count() const { return errors_; }
    // Drains glGetError (the fallback where KHR_debug is absent); returns the new count.
    int check_errors(std::string_view where);
    // Renderer and version strings, for logs.
    std::string description() const;

    void log(std::string_view line) const;
    void note_error() { ++errors_; }

protected:
    Context(Api api, LogSink log);
    // Installs the KHR_debug callback where present; false without KHR_debug.
    bool install_debug_output();

private:
    Api api_;
    LogSink log_;
    int errors_ = 0;
};

// What adopt_current_context may change in the game's context: nothing unless asked.
struct AdoptDesc {
    Api api = Api::gl33;
    // Install sinew's KHR_debug callback (GL errors logged and counted). The game's own
    // callback, its user pointer and the GL_DEBUG_OUTPUT / _SYNCHRONOUS switches are saved and
    // put back when the Context is destroyed.
    bool debug_output = false;
    LogSink log;  // defaults to stderr
};

// The game's own context, current on this thread: sinew creates nothing and owns nothing, it
// only learns the API and logs. The caller keeps the context current while sinew draws and
// destroys it after sinew's objects (the Context first).
std::unique_ptr<Context> adopt_current_context(const AdoptDesc& desc = {});

}  // namespace sinew::engine
