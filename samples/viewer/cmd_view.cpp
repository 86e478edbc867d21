// sinew view (MODEL | --demo): a window with an orbit camera (drag to turn, scroll to zoom)
// and a Dear ImGui panel: clips, play/pause, speed, time scrub, cross-fade to another clip, a
// masked layer with its weight, skeleton overlay, wireframe, frame time.
// --frames N closes the window after N frames (the smoke test); --screenshot OUT.png saves the
// last of them, panel included.
#include "commands.hpp"
#include "scene.hpp"

#include <sinew/demo/character.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/platform/context.hpp>

#include <epoxy/gl.h>  // before GLFW, which would include GL/gl.h
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace sinew::viewer {

namespace {

struct ImGuiSession {
    ImGuiSession(GLFWwindow* window, bool gles) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini written beside the user's files
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init(gles ? "#version 300 es" : "#version 330 core");
    }
    ~ImGuiSession() {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
};

bool clip_combo(const char* label, const animation::Model& model, int& clip) {
    const char* current = clip >= 0 ? model.clips[std::size_t(clip)].name().c_str() : "(rest pose)";
    bool changed = false;
    if (ImGui::BeginCombo(label, current)) {
        for (int i = -1; i < int(model.clips.size()); ++i) {
            const char* name = i >= 0 ? model.clips[std::size_t(i)].name().c_str() : "(rest pose)";
            if (ImGui::Selectable(name, i == clip)) {
                clip = i;
                changed = true;
            }
        }
        ImGui::EndCombo();
    }
    return changed;
}

// Key presses for the panel-less mode: pressed() is true once per press.
class Keys {
public:
    void update(GLFWwindow* window) {
        for (int key = 0; key <= GLFW_KEY_LAST; ++key) {
            const bool now = glfwGetKey(window, key) == GLFW_PRESS;
            pressed_[std::size_t(key)] = now && !down_[std::size_t(key)];
            down_[std::size_t(key)] = now;
        }
    }
    bool pressed(int key) const { return pressed_[std::size_t(key)]; }
    bool down(int key) const { return down_[std::size_t(key)]; }

private:
    std::array<bool, GLFW_KEY_LAST + 1> down_{}, pressed_{};
};

float duration_of(const animation::Model& model, int clip) {
    return clip >= 0 ? model.clips[std::size_t(clip)].duration() : 0.0f;
}

}  // namespace

int view_command(cli::Args& args) {
    const auto api = engine::parse_api(args.value_or("--api", "gl33"));
    const auto size = cli::parse_size("--size", args.value_or("--size", "1280x720"));
    const auto frames_text = args.value("--frames");
    const int frames = frames_text ? cli::parse_int("--frames", *frames_text, 1, 1000000) : 0;
    const auto shader_folder = args.value("--shaders");
    const auto screenshot = args.value("--screenshot");
    // The viewer has 4 shadow cascades unless told otherwise (--cascades 0: none), so the panel
    // can change them live.
    const auto cascades_text = args.value("--cascades");
    SceneOptions options = parse_scene_options(args);
    args.finish();
    options.cascades = cascades_text ? cli::parse_int("--cascades", *cascades_text, 0, 4) : 4;
    if (screenshot && frames == 0) throw Error("--screenshot needs --frames N (the shot is of the last frame)");

    engine::ContextDesc desc;
    desc.api = api;
    desc.width = size.width;
    desc.height = size.height;
    desc.title = "sinew view";
    auto context = platform::create_window_context(desc);
    const engine::ShaderLibrary shaders(shader_folder ? std::filesystem::path(*shader_folder) : std::filesystem::path());
    Scene scene(*context, shaders, options);
    for (const auto& warning : scene.model().warnings) context->log("warning: " + warning);
    const auto& model = scene.model();
    // Debian's libimgui builds its OpenGL 3 backend for desktop GL (it calls glPolygonMode and
    // GL_PRIMITIVE_RESTART, which GLES 3.0 lacks), so on GLES the viewer has keys, no panel.
    const bool panel = !context->is_gles();
    std::optional<ImGuiSession> imgui;
    if (panel)
        imgui.emplace(context->window(), false);
    else
        context->log("view: no panel on GLES 3.0 (Debian's Dear ImGui backend is desktop GL); keys: space play/pause, "
                     "C next clip, F cross-fade to the next clip, K skeleton, P foot placement, L look-at (--motion), arrows orbit, "
                     "+/- zoom");

    // The orbit starts where the automatic framing put the camera.
    engine::OrbitCamera orbit;
    {
        const auto c = scene.camera();
        const glm::vec3 offset = c.position - c.target;
        orbit.target = c.target;
        orbit.distance = glm::length(offset);
        orbit.yaw_degrees = glm::degrees(std::atan2(offset.x, offset.z));
        orbit.pitch_degrees = glm::degrees(std::asin(offset.y / std::max(orbit.distance, 1e-6f)));
    }
    const auto base_camera = scene.camera();

    // Panel state.
    int clip = scene.clip(), fade_target = model.clips.size() > 1 ? 1 : clip, layer_clip = -1;
    float time = 0.0f, speed = 1.0f, fade_duration = 0.5f, layer_weight = 1.0f;
    bool playing = true, skeleton = options.skeleton, wireframe = false, upper_body_mask = true;
    bool foot_placement = true, look_at = true;  // with --motion
    float fade_elapsed = -1.0f, fade_target_time = 0.0f;
    std::vector<float> full_mask(model.skeleton.size(), 1.0f);
    const std::vector<float> upper_mask =
        options.model.empty() ? demo::upper_body_mask(model.skeleton) : full_mask;
    int show_mode = options.show == SceneOptions::Show::cascades ? 1 : options.show == SceneOptions::Show::shadowmaps ? 2 : 0;
    engine::Texture shadow_map_texture;
    double smoothed_ms = 0.0;
    Keys keys;
    auto last = std::chrono::steady_clock::now();

    for (int k = 0; !context->should_close() && (frames == 0 || k < frames); ++k) {
        context->poll_events();
        const auto now = std::chrono::steady_clock::now();
        const float dt = frames ? 1.0f / 60.0f : std::chrono::duration<float>(now - last).count();
        last = now;
        smoothed_ms = smoothed_ms * 0.95 + 0.05 * double(dt) * 1000.0;

        if (panel) {
            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(380, 0), ImGuiCond_FirstUseEver);
            ImGui::Begin("sinew");
            ImGui::Text("%s", model.source.c_str());
            ImGui::Text("%.2f ms a frame (%.0f fps)", smoothed_ms, smoothed_ms > 0 ? 1000.0 / smoothed_ms : 0.0);
            if (clip_combo("clip", model, clip)) time = 0.0f;
            ImGui::Checkbox("play", &playing);
            ImGui::SameLine();
            ImGui::SliderFloat("speed", &speed, -2.0f, 2.0f);
            const float duration = duration_of(model, clip);
            ImGui::SliderFloat("time", &time, 0.0f, std::max(duration, 1e-3f), "%.3f s");
            ImGui::Separator();
            clip_combo("fade to", model, fade_target);
            ImGui::SliderFloat("fade seconds", &fade_duration, 0.0f, 3.0f);
            if (ImGui::Button("cross-fade") && fade_target >= 0) {
                fade_elapsed = 0.0f;
                fade_target_time = 0.0f;
            }
            ImGui::Separator();
            clip_combo("layer", model, layer_clip);
            ImGui::SliderFloat("layer weight", &layer_weight, 0.0f, 1.0f);
            if (options.model.empty()) ImGui::Checkbox("layer on the upper body only", &upper_body_mask);
            ImGui::Separator();
            if (scene.motion()) {
                ImGui::Checkbox("foot placement", &foot_placement);
                ImGui::SameLine();
                ImGui::Checkbox("look-at", &look_at);
            }
            ImGui::Checkbox("skeleton", &skeleton);
            if (!context->is_gles()) {
                ImGui::SameLine();
                ImGui::Checkbox("wireframe", &wireframe);
            }
            if (scene.has_shadows() && ImGui::CollapsingHeader("shadows", ImGuiTreeNodeFlags_DefaultOpen)) {
            auto settings = scene.renderer().shadow_settings();
            bool changed = ImGui::SliderInt("cascades", &settings.cascades, 1, 4);
            changed |= ImGui::SliderFloat("lambda", &settings.lambda, 0.0f, 1.0f);
            int resolution_step = int(std::log2(float(settings.resolution)));
            if (ImGui::SliderInt("resolution", &resolution_step, 8, 12, "")) {
                settings.resolution = 1 << resolution_step;
                changed = true;
            }
            ImGui::SameLine();
            ImGui::Text("%d", settings.resolution);
            changed |= ImGui::Checkbox("stable", &settings.stable);
            changed |= ImGui::SliderFloat("slope bias", &settings.bias.slope, 0.0f, 6.0f);
            changed |= ImGui::SliderFloat("constant bias (texels)", &settings.bias.constant_texels, 0.0f, 8.0f);
            changed |= ImGui::SliderFloat("normal offset (texels)", &settings.bias.normal_offset_texels, 0.0f, 6.0f);
            changed |= ImGui::SliderInt("PCF radius", &settings.pcf_radius, 0, 3);
            if (changed) scene.configure_shadows(settings);
            ImGui::RadioButton("lit", &show_mode, 0);
            ImGui::SameLine();
            ImGui::RadioButton("cascades", &show_mode, 1);
            ImGui::SameLine();
            ImGui::RadioButton("shadow maps", &show_mode, 2);
        }
        if (ImGui::Button("reset camera")) {
                const glm::vec3 offset = base_camera.position - base_camera.target;
                orbit.distance = glm::length(offset);
                orbit.yaw_degrees = glm::degrees(std::atan2(offset.x, offset.z));
                orbit.pitch_degrees = glm::degrees(std::asin(offset.y / std::max(orbit.distance, 1e-6f)));
            }
            ImGui::End();

            // Mouse on the scene (not on the panel): drag turns the orbit, the wheel zooms.
            const ImGuiIO& io = ImGui::GetIO();
            if (!io.WantCaptureMouse) {
                if (ImGui::IsMouseDragging(ImGuiMouseButton_Left))
                    orbit.rotate(-io.MouseDelta.x * 0.3f, io.MouseDelta.y * 0.3f);
                if (io.MouseWheel != 0.0f) orbit.zoom(std::pow(0.9f, io.MouseWheel));
            }
        } else {
            keys.update(context->window());
            if (keys.pressed(GLFW_KEY_SPACE)) playing = !playing;
            if (keys.pressed(GLFW_KEY_K)) skeleton = !skeleton;
            if (keys.pressed(GLFW_KEY_P)) foot_placement = !foot_placement;
            if (keys.pressed(GLFW_KEY_L)) look_at = !look_at;
            const int clip_count = int(model.clips.size());
            if (keys.pressed(GLFW_KEY_C) && clip_count > 0) {
                clip = (clip + 1) % clip_count;
                time = 0.0f;
            }
            if (keys.pressed(GLFW_KEY_F) && clip_count > 1 && fade_elapsed < 0.0f) {
                fade_target = (clip + 1) % clip_count;
                fade_elapsed = 0.0f;
                fade_target_time = 0.0f;
            }
            if (keys.down(GLFW_KEY_LEFT)) orbit.rotate(90.0f * dt, 0.0f);
            if (keys.down(GLFW_KEY_RIGHT)) orbit.rotate(-90.0f * dt, 0.0f);
            if (keys.down(GLFW_KEY_UP)) orbit.rotate(0.0f, 45.0f * dt);
            if (keys.down(GLFW_KEY_DOWN)) orbit.rotate(0.0f, -45.0f * dt);
            if (keys.down(GLFW_KEY_EQUAL) || keys.down(GLFW_KEY_KP_ADD)) orbit.zoom(1.0f - dt);
            if (keys.down(GLFW_KEY_MINUS) || keys.down(GLFW_KEY_KP_SUBTRACT)) orbit.zoom(1.0f + dt);
        }

        if (playing) time += dt * speed;
        animation::AnimatorInput input;
        input.base = {clip, time, animation::Wrap::loop};
        if (fade_elapsed >= 0.0f) {
            if (playing) {
                fade_elapsed += dt;
                fade_target_time += dt * speed;
            }
            input.target = {fade_target, fade_target_time, animation::Wrap::loop};
            input.fade_elapsed = fade_elapsed;
            input.fade_duration = fade_duration;
            if (fade_elapsed >= fade_duration) {  // the fade is over: the target is the clip now
                clip = fade_target;
                time = fade_target_time;
                fade_elapsed = -1.0f;
                input.base = {clip, time, animation::Wrap::loop};
                input.fade_duration = 0.0f;
            }
        }
        if (layer_clip >= 0) {
            input.layer = {layer_clip, time, animation::Wrap::loop};
            input.layer_mask = upper_body_mask ? upper_mask : full_mask;
            input.layer_weight = layer_weight;
        }

        int w = 0, h = 0;
        context->framebuffer_size(w, h);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, w, h);
        engine::Camera camera = base_camera;
        camera.position = orbit.position();
        camera.target = orbit.target;
        scene.set_camera(camera);
        scene.set_skeleton_visible(skeleton);
        scene.set_motion_parts(foot_placement, look_at);
        scene.set_wireframe(wireframe);
        scene.set_show_cascades(show_mode == 1);
        scene.draw(input, w, h);
        if (panel && show_mode == 2 && scene.has_shadows()) {
            // The depth layers as an image in their own window (made after the scene's draw).
            shadow_map_texture = engine::Texture(scene.shadow_maps_image(192), {GL_CLAMP_TO_EDGE, GL_LINEAR, GL_LINEAR, false});
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            glViewport(0, 0, w, h);
            ImGui::SetNextWindowPos(ImVec2(10.0f, float(h) - 240.0f), ImGuiCond_FirstUseEver);
            ImGui::Begin("shadow maps");
            ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(shadow_map_texture.id())),
                         ImVec2(float(shadow_map_texture.width()), float(shadow_map_texture.height())));
            ImGui::End();
        }
        if (panel) {
            ImGui::Render();
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        }
        if (screenshot && k == frames - 1) {
            glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
            raster::Image shot = engine::read_pixels(w, h);
            for (std::size_t i = 3; i < shot.rgba.size(); i += 4) shot.rgba[i] = 255;
            engine::save_image(shot, *screenshot);
        }
        context->swap_buffers();
        context->check_errors("view frame " + std::to_string(k));
    }
    return context->error_count() > 0 ? 1 : 0;
}

}  // namespace sinew::viewer
