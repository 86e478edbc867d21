// A game that owns its GL context, its GL loader and its loop, and asks sinew to animate and to
// draw the frame. It makes its own headless EGL context, loads the GL entry points it calls
// itself from Khronos' glcorearb.h through eglGetProcAddress (no libepoxy: sinew's headers
// include no GL loader), loads a model file, cross-fades the demo character from walking to
// idling, draws one frame with cascaded shadows through renderer::FrameRenderer, and checks
// that the character's shadow darkens the ground and that its own debug callback survives.
//   consumer MODEL_FILE [FRAME.png]
// The game's own EGL and GL declarations come first; sinew's headers follow them.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <sinew/animation/animator.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/import/load.hpp>
#include <sinew/renderer/frame_renderer.hpp>

#include <glm/glm.hpp>

#include <cstdio>
#include <exception>
#include <stdexcept>

namespace {

// The game's own context: Mesa's surfaceless EGL platform, OpenGL 3.3 core.
struct GameContext {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    GameContext() {
        const auto get_platform_display =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (get_platform_display) display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr)) throw std::runtime_error("no EGL");
        eglBindAPI(EGL_OPENGL_API);
        const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLConfig config;
        EGLint count = 0;
        eglChooseConfig(display, config_attributes, &config, 1, &count);
        const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        context = eglCreateContext(display, count ? config : nullptr, EGL_NO_CONTEXT, attributes);
        if (context == EGL_NO_CONTEXT || !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
            throw std::runtime_error("no GL 3.3 context");
    }
    ~GameContext() {
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display, context);
        eglTerminate(display);
    }
};

// The game's loader: the few GL calls it makes itself.
struct GameGl {
    PFNGLGETSTRINGPROC GetString;
    PFNGLDEBUGMESSAGECALLBACKPROC DebugMessageCallback;
    PFNGLGETPOINTERVPROC GetPointerv;
    template <class F>
    static F load(const char* name) {
        auto f = reinterpret_cast<F>(eglGetProcAddress(name));
        if (!f) throw std::runtime_error(std::string("no ") + name);
        return f;
    }
    GameGl()
        : GetString(load<PFNGLGETSTRINGPROC>("glGetString")),
          DebugMessageCallback(load<PFNGLDEBUGMESSAGECALLBACKPROC>("glDebugMessageCallback")),
          GetPointerv(load<PFNGLGETPOINTERVPROC>("glGetPointerv")) {}
};

int game_debug_messages = 0;
void APIENTRY game_debug_callback(GLenum, GLenum, GLuint, GLenum, GLsizei, const GLchar*, const void*) {
    ++game_debug_messages;
}

}  // namespace

int main(int argc, char** argv) try {
    using namespace sinew;
    if (argc < 2 || argc > 3) throw std::runtime_error("usage: consumer MODEL_FILE [FRAME.png]");
    GameContext game;
    const GameGl gl;
    std::printf("consumer: %s\n", reinterpret_cast<const char*>(gl.GetString(GL_RENDERER)));
    gl.DebugMessageCallback(game_debug_callback, &game);
    {
        // sinew learns the API and owns nothing; debug output stays the game's.
        auto context = engine::adopt_current_context();
        const engine::ShaderLibrary shaders;

        // A file through the importer (its skeleton and clips), and the demo character to show.
        const animation::Model file = import::load(argv[1]);
        std::printf("%s: %zu joints, %zu clips\n", argv[1], file.skeleton.size(), file.clips.size());
        const animation::Model hero = demo::make_character();
        const engine::SkinnedModel gpu(*context, hero);
        engine::ModelPalettes palettes = engine::make_palettes(hero);
        animation::Animator animator(hero);
        animation::AnimatorInput input;
        input.base = {hero.find_clip("walk"), 0.4f};
        input.target = {hero.find_clip("idle"), 0.1f};
        input.fade_elapsed = 0.25f;  // half way through a half-second cross-fade
        input.fade_duration = 0.5f;
        animator.update(input);
        engine::compute_palettes(hero, animator.models(), palettes);

        // The game's camera, light, ground and frame; sinew culls, fills four cascades and draws.
        renderer::Frame frame;
        frame.camera.position = {1.5f, 1.6f, 4.0f};
        frame.camera.target = {0.0f, 0.9f, 0.0f};
        frame.light.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.2f));
        frame.light.position = -frame.light.direction * 20.0f;
        frame.width = frame.height = 256;
        const engine::Mesh plane = engine::upload(engine::make_plane(6.0f));
        const renderer::StaticMesh ground{&plane, {.color = {0.8f, 0.8f, 0.8f, 1.0f}, .phong = {0.2f, 0.8f, 0.0f, 40.0f}},
                                          glm::mat4(1.0f), {{-6, 0, -6}, {6, 0, 6}}, false};
        const renderer::Character character{&gpu, &palettes};
        frame.characters = {&character, 1};
        frame.meshes = {&ground, 1};
        renderer::FrameRenderer renderer(*context, shaders, {.cascades = 4, .resolution = 1024},
                                         {.clear_color = {0.1f, 0.1f, 0.1f, 1.0f}});
        const engine::RenderTarget target(256, 256);
        target.bind();
        renderer.render(frame);
        const raster::Image image = target.read();
        if (argc == 3) engine::save_image(image, argv[2]);

        // The check: where the light ray through the character's chest meets the ground is in
        // shadow, darker than open ground in front of the character, on the light's side.
        const glm::vec3 light_direction = frame.light.direction;
        const glm::vec3 chest = glm::vec3(animator.models()[std::size_t(hero.skeleton.find("chest"))][3]);
        const glm::vec3 shadow_point = chest + light_direction * (chest.y / -light_direction.y);
        const glm::mat4 view_projection = frame.camera.view_projection(1.0f);
        const auto pixel_of = [&](glm::vec3 world) {
            const glm::vec4 clip = view_projection * glm::vec4(world, 1.0f);
            const glm::ivec2 p((clip.x / clip.w * 0.5f + 0.5f) * 256.0f, (0.5f - clip.y / clip.w * 0.5f) * 256.0f);
            if (clip.w <= 0.0f || p.x < 0 || p.y < 0 || p.x >= 256 || p.y >= 256) throw std::runtime_error("check point off screen");
            return p;
        };
        const glm::ivec2 shadowed = pixel_of(shadow_point), open = pixel_of({0.9f, 0.0f, 1.2f});
        const int dark = image.pixel(shadowed.x, shadowed.y)[1], lit = image.pixel(open.x, open.y)[1];
        std::printf("ground in the shadow %d, in the open %d, GL errors %d\n", dark, lit, context->check_errors("frame"));
        if (!(dark + 40 < lit) || context->error_count() != 0) {
            std::fprintf(stderr, "consumer: the character's shadow is missing\n");
            return 1;
        }
    }
    void* callback = nullptr;
    gl.GetPointerv(GL_DEBUG_CALLBACK_FUNCTION, &callback);
    if (callback != reinterpret_cast<void*>(&game_debug_callback)) {
        std::fprintf(stderr, "consumer: sinew replaced the game's debug callback\n");
        return 1;
    }
    std::printf("consumer: ok\n");
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
}
