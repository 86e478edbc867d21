// A GLFW window with a GL 3.3 core or GLES 3.0 context. GLFW itself keeps process-wide state;
// this context initialises it when created and terminates it when destroyed, so one window
// context at a time is supported.
#include <sinew/animation/error.hpp>
#include <sinew/platform/context.hpp>

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>

#include <string>

namespace sinew::platform {

using engine::Api;
using engine::Context;
using engine::ContextDesc;

namespace {

class GlfwContext final : public Context {
public:
    explicit GlfwContext(const ContextDesc& desc) : Context(desc.api, desc.log) {
        if (!glfwInit()) {
            const char* description = nullptr;
            glfwGetError(&description);
            throw Error(std::string("window: cannot initialise GLFW (") + (description ? description : "no display") +
                        ")");
        }
        glfwDefaultWindowHints();
        if (desc.api == Api::gles30) {
            glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_ES_API);
            glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
            glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
        } else {
            glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
            glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
            glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
            glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
            glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        }
        glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, desc.debug ? GLFW_TRUE : GLFW_FALSE);
        glfwWindowHint(GLFW_VISIBLE, desc.visible ? GLFW_TRUE : GLFW_FALSE);
        glfwWindowHint(GLFW_DEPTH_BITS, 24);
        window_ = glfwCreateWindow(desc.width, desc.height, desc.title.c_str(), nullptr, nullptr);
        if (!window_) {
            const char* description = nullptr;
            glfwGetError(&description);
            glfwTerminate();
            throw Error(std::string("window: cannot create a ") +
                        (desc.api == Api::gles30 ? "GLES 3.0" : "GL 3.3 core") + " window (" +
                        (description ? description : "unknown reason") + ")");
        }
        glfwMakeContextCurrent(window_);
        glfwSwapInterval(1);
        if (desc.debug) install_debug_output();
    }

    ~GlfwContext() override {
        glfwDestroyWindow(window_);
        glfwTerminate();
    }

    bool headless() const override { return false; }
    void make_current() override { glfwMakeContextCurrent(window_); }
    void swap_buffers() override { glfwSwapBuffers(window_); }
    void poll_events() override { glfwPollEvents(); }
    bool should_close() const override { return glfwWindowShouldClose(window_); }
    void framebuffer_size(int& width, int& height) const override {
        glfwGetFramebufferSize(window_, &width, &height);
    }
    GLFWwindow* window() const override { return window_; }

private:
    GLFWwindow* window_ = nullptr;
};

}  // namespace

std::unique_ptr<Context> create_window_context(const ContextDesc& desc) {
    return std::make_unique<GlfwContext>(desc);
}

}  // namespace sinew::platform
