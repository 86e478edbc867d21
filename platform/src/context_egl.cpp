// Headless EGL: no window and no display server. Mesa's surfaceless platform first (what
// llvmpipe in a container offers), then an EGL device, then the default display + pbuffer.
#include <sinew/animation/error.hpp>
#include <sinew/platform/context.hpp>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <string>
#include <vector>

namespace sinew::platform {

using engine::Api;
using engine::Context;
using engine::ContextDesc;

namespace {

bool has_extension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

std::string egl_error_text(EGLint e) {
    switch (e) {
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        default: return "EGL error " + std::to_string(e);
    }
}

class EglContext final : public Context {
public:
    explicit EglContext(const ContextDesc& desc) : Context(desc.api, desc.log) {
        open_display();
        const bool gles = desc.api == Api::gles30;
        if (!eglBindAPI(gles ? EGL_OPENGL_ES_API : EGL_OPENGL_API))
            fail(std::string("eglBindAPI(") + (gles ? "OpenGL ES" : "OpenGL") + ") failed");

        const EGLint surface_bit = surfaceless_ ? 0 : EGL_PBUFFER_BIT;
        const EGLint config_attributes[] = {EGL_SURFACE_TYPE,    surface_bit,
                                            EGL_RENDERABLE_TYPE, gles ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT,
                                            EGL_RED_SIZE,        8,
                                            EGL_GREEN_SIZE,      8,
                                            EGL_BLUE_SIZE,       8,
                                            EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (!eglChooseConfig(display_, config_attributes, &config, 1, &count) || count == 0)
            fail(std::string("no EGL config for ") + (gles ? "OpenGL ES 3.0" : "OpenGL 3.3"));

        std::vector<EGLint> attributes = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, gles ? 0 : 3};
        if (!gles) {
            attributes.insert(attributes.end(),
                              {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT});
        }
        if (desc.debug) attributes.insert(attributes.end(), {EGL_CONTEXT_OPENGL_DEBUG, EGL_TRUE});
        attributes.push_back(EGL_NONE);
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, attributes.data());
        if (context_ == EGL_NO_CONTEXT && desc.debug) {
            // Some drivers refuse the debug flag; a context without it still reports glGetError.
            attributes.erase(attributes.end() - 3, attributes.end() - 1);
            context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, attributes.data());
        }
        if (context_ == EGL_NO_CONTEXT)
            fail(std::string("cannot create an ") + (gles ? "OpenGL ES 3.0" : "OpenGL 3.3 core") + " context (" +
                 egl_error_text(eglGetError()) + ")");

        if (!surfaceless_) {
            const EGLint pbuffer_attributes[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
            surface_ = eglCreatePbufferSurface(display_, config, pbuffer_attributes);
            if (surface_ == EGL_NO_SURFACE) fail("cannot create a pbuffer (" + egl_error_text(eglGetError()) + ")");
        }
        make_current();
        if (desc.debug) install_debug_output();
    }

    ~EglContext() override {
        if (display_ == EGL_NO_DISPLAY) return;
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
        if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
        eglTerminate(display_);
    }

    bool headless() const override { return true; }

    void make_current() override {
        if (!eglMakeCurrent(display_, surface_, surface_, context_))
            throw Error("egl: eglMakeCurrent failed (" + egl_error_text(eglGetError()) + ")");
    }

private:
    [[noreturn]] void fail(const std::string& what) {
        if (display_ != EGL_NO_DISPLAY) eglTerminate(display_);
        display_ = EGL_NO_DISPLAY;
        throw Error("egl: " + what);
    }

    bool try_initialize(EGLDisplay display) {
        if (display == EGL_NO_DISPLAY) return false;
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display, &major, &minor)) return false;
        display_ = display;
        return true;
    }

    void open_display() {
        // Client extensions are queried on EGL_NO_DISPLAY; it fails (NULL) without EGL 1.5 client
        // extension support, and then only the default display is left.
        const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        if (has_extension(client, "EGL_MESA_platform_surfaceless") &&
            try_initialize(eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr))) {
            surfaceless_ = true;
            return;
        }
        if (has_extension(client, "EGL_EXT_platform_device") && has_extension(client, "EGL_EXT_device_enumeration")) {
            EGLDeviceEXT devices[8];
            EGLint count = 0;
            if (eglQueryDevicesEXT(8, devices, &count)) {
                for (EGLint i = 0; i < count; ++i) {
                    if (try_initialize(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr))) {
                        surfaceless_ = has_extension(eglQueryString(display_, EGL_EXTENSIONS),
                                                     "EGL_KHR_surfaceless_context");
                        return;
                    }
                }
            }
        }
        if (try_initialize(eglGetDisplay(EGL_DEFAULT_DISPLAY))) return;
        throw Error("egl: no EGL display available (tried Mesa surfaceless, EGL devices, the default display)");
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    EGLSurface surface_ = EGL_NO_SURFACE;
    bool surfaceless_ = false;
};

}  // namespace

std::unique_ptr<Context> create_headless_context(const ContextDesc& desc) {
    return std::make_unique<EglContext>(desc);
}

}  // namespace sinew::platform
