// A game that owns its GL context and its loop, and asks sinew only to animate, to upload the
// palette and to render the shadow cascades. It makes its own headless EGL context, loads a
// model file, cross-fades the demo character from walking to idling, draws one frame with
// cascaded shadows, and checks that the character's shadow darkens the ground.
//   consumer MODEL_FILE [FRAME.png]
#include <sinew/animation/animator.hpp>
#include <sinew/animation/bounds.hpp>
#include <sinew/animation/demo_character.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/import/load.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_map.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>

#include <epoxy/egl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cstdio>
#include <exception>

namespace {

// The game's own context: Mesa's surfaceless EGL platform, OpenGL 3.3 core.
struct GameContext {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    GameContext() {
        display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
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

}  // namespace

int main(int argc, char** argv) try {
    using namespace sinew;
    if (argc < 2 || argc > 3) throw std::runtime_error("usage: consumer MODEL_FILE [FRAME.png]");
    GameContext game;
    {
        auto context = engine::adopt_current_context({});  // sinew learns the API, owns nothing
        const engine::ShaderLibrary shaders;

        // A file through the importer (its skeleton and clips), and the demo character to show.
        const animation::Model file = import::load(argv[1]);
        std::printf("%s: %zu joints, %zu clips\n", argv[1], file.skeleton.size(), file.clips.size());
        const animation::Model hero = animation::make_demo_character();
        engine::SkinnedModel gpu(*context, shaders, hero, shadows::shadow_defines());
        engine::ModelPalettes palettes = engine::make_palettes(hero);
        animation::Animator animator(hero);
        animation::AnimatorInput input;
        input.base = {hero.find_clip("walk"), 0.4f};
        input.target = {hero.find_clip("idle"), 0.1f};
        input.fade_elapsed = 0.25f;  // half way through a half-second cross-fade
        input.fade_duration = 0.5f;
        animator.update(input);
        engine::compute_palettes(hero, animator.models(), palettes);

        // The game's camera and light; sinew fits four cascades and fills them.
        engine::Camera camera;
        camera.position = {1.5f, 1.6f, 4.0f};
        camera.target = {0.0f, 0.9f, 0.0f};
        const glm::vec3 light_direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.2f));
        shadows::CascadeSettings settings;
        settings.resolution = 1024;
        const shadows::CascadeSet cascades = shadows::compute_cascades(
            settings, shadows::cascade_camera(camera, 1.0f), light_direction, {{-6, 0, -6}, {6, 2, 6}});
        // The character's box this frame, from its palette: what culling and the next frame's
        // clear go by.
        const std::vector<animation::Aabb> slots = animation::slot_bounds(hero.meshes[0]);
        const animation::Aabb hero_box = animation::skinned_bounds(slots, palettes.meshes[0]);
        shadows::ShadowMapArray maps(settings.resolution, settings.count);
        maps.render(cascades, {}, [&](shadows::CascadeLayer& layer) {
            if (!layer.admit(hero_box)) return;
            gpu.depth_program().use();
            glUniformMatrix4fv(gpu.depth_program().uniform("uLightViewProj"), 1, GL_FALSE,
                               glm::value_ptr(layer.cascade().light_view_proj));
            gpu.draw_with(gpu.depth_program(), palettes, glm::mat4(1.0f), true);
        });

        // The game draws its own ground with sinew's lit shader (any shader including
        // shadow.glsl would do) and the character through sinew.
        engine::RenderTarget frame(256, 256);
        frame.bind();
        glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        const glm::mat4 view = camera.view(), projection = camera.projection(1.0f);
        const engine::Program ground = engine::build_program(shaders, context->api(), {"lit.vert", "lit.frag", shadows::shadow_defines()});
        const engine::Mesh plane = engine::upload(engine::make_plane(6.0f));
        ground.use();
        const glm::mat4 model(1.0f), model_view = view * model, normal = glm::transpose(glm::inverse(model_view));
        const glm::vec3 light_view = glm::vec3(view * glm::vec4(-light_direction * 20.0f, 1.0f));
        glUniformMatrix4fv(ground.uniform("uModel"), 1, GL_FALSE, glm::value_ptr(model));
        glUniformMatrix4fv(ground.uniform("uModelView"), 1, GL_FALSE, glm::value_ptr(model_view));
        glUniformMatrix4fv(ground.uniform("uProjection"), 1, GL_FALSE, glm::value_ptr(projection));
        glUniformMatrix4fv(ground.uniform("uNormalMat"), 1, GL_FALSE, glm::value_ptr(normal));
        glUniform3fv(ground.uniform("uLightPosViewSpace"), 1, glm::value_ptr(light_view));
        glUniform4f(ground.uniform("uColor"), 0.8f, 0.8f, 0.8f, 1.0f);
        glUniform1f(ground.uniform("uAmbient"), 0.2f);
        glUniform1f(ground.uniform("uDiffuse"), 0.8f);
        shadows::set_shadow_uniforms(ground, cascades, maps, 1);
        plane.draw();
        engine::Light light;
        light.position = -light_direction * 20.0f;
        shadows::set_shadow_uniforms(gpu.lit_program(), cascades, maps, 1);
        gpu.draw(palettes, glm::mat4(1.0f), view, projection, light);
        const engine::Image image = frame.read();
        if (argc == 3) engine::save_image(image, argv[2]);

        // The check: where the light ray through the character's chest meets the ground is in
        // shadow, darker than open ground in front of the character, on the light's side.
        const glm::vec3 chest = glm::vec3(animator.models()[std::size_t(hero.skeleton.find("chest"))][3]);
        const glm::vec3 shadow_point = chest + light_direction * (chest.y / -light_direction.y);
        const auto pixel_of = [&](glm::vec3 world) {
            const glm::vec4 clip = projection * view * glm::vec4(world, 1.0f);
            const glm::ivec2 p((clip.x / clip.w * 0.5f + 0.5f) * 256.0f, (0.5f - clip.y / clip.w * 0.5f) * 256.0f);
            if (clip.w <= 0.0f || p.x < 0 || p.y < 0 || p.x >= 256 || p.y >= 256) throw std::runtime_error("check point off screen");
            return p;
        };
        const glm::ivec2 shadowed = pixel_of(shadow_point), open = pixel_of({0.9f, 0.0f, 1.2f});
        const int dark = image.pixel(shadowed.x, shadowed.y)[1], lit = image.pixel(open.x, open.y)[1];
        std::printf("ground in the shadow %d, in the open %d, GL errors %d\n", dark, lit, context->error_count());
        if (!(dark + 40 < lit) || context->error_count() != 0) {
            std::fprintf(stderr, "consumer: the character's shadow is missing\n");
            return 1;
        }
    }
    std::printf("consumer: ok\n");
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
}
