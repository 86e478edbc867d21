// sinew render (MODEL | --demo): headless frames of a model playing a clip, plus a contact sheet.
#include "commands.hpp"
#include "follow_camera.hpp"
#include "../common/output_folder.hpp"
#include "progress.hpp"
#include "scene.hpp"

#include <sinew/engine/framebuffer.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/shadows/cascade_report.hpp>
#include <sinew/tooling/image_compare.hpp>

#include <cmath>
#include <filesystem>
#include <vector>

namespace sinew::viewer {

namespace {

std::string frame_name(int index) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", index);
    return name;
}

}  // namespace

int render_command(cli::Args& args) {
    const auto time_text = args.value("--time");
    const auto frames_text = args.value("--frames");
    const int frames = frames_text ? cli::parse_int("--frames", *frames_text, 1, 100000) : 1;
    const double fps = cli::parse_double("--fps", args.value_or("--fps", "30"));
    const auto size = cli::parse_size("--size", args.value_or("--size", "640x480"));
    const auto api = engine::parse_api(args.value_or("--api", "gl33"));
    const auto out_text = args.value("--out");
    const auto shader_folder = args.value("--shaders");
    const SceneOptions scene_options = parse_scene_options(args);
    const bool follow = args.flag("--follow");
    args.finish();
    if (!out_text) throw Error("--out DIR is required");
    if (time_text && frames_text) throw Error("--time and --frames: give one (a still, or frames from time 0)");
    if (fps <= 0) throw Error("--fps: must be positive");
    if (scene_options.cascades == 0 && !scene_options.shadow_flag.empty())
        throw Error(scene_options.shadow_flag + ": only with --cascades M (without it the frame has no shadows)");
    const double start = time_text ? cli::parse_double("--time", *time_text) : 0.0;

    engine::ContextDesc desc;
    desc.api = api;
    auto context = platform::create_headless_context(desc);
    const engine::ShaderLibrary shaders(shader_folder ? std::filesystem::path(*shader_folder) : std::filesystem::path());
    Scene scene(*context, shaders, scene_options);
    for (const auto& warning : scene.model().warnings) context->log("warning: " + warning);
    if (follow && scene.motion()) throw Error("--follow: not with --motion (which follows the walk itself)");
    const std::optional<FollowCamera> follower =
        follow ? std::optional<FollowCamera>(std::in_place, scene.model(), scene.clip(), scene_options.camera) : std::nullopt;

    // The output folder only once the inputs are known good: a refused model leaves nothing.
    samples::OutputFolder out(*out_text, "--out");
    engine::RenderTarget target(size.width, size.height);
    std::vector<raster::Image> thumbnails;
    const Progress progress("render", frames);
    for (int k = 0; k < frames; ++k) {
        target.bind();
        if (follower) scene.set_camera(follower->at(float(start + double(k) / fps)));
        scene.draw(float(start + double(k) / fps), size.width, size.height);
        auto image = scene_options.show == SceneOptions::Show::shadowmaps ? scene.shadow_maps_image(size.height / 2)
                                                                          : target.read();
        if (scene_options.show == SceneOptions::Show::texel_density) shadows::draw_texel_density_legend(image);
        if (context->check_errors("render frame " + std::to_string(k)) > 0)
            throw Error(std::to_string(context->error_count()) + " GL errors while rendering");
        out.write_image(frame_name(k), image);
        thumbnails.push_back(std::move(image));
        progress.step(k + 1);
    }
    if (frames > 1) {
        const int columns = int(std::ceil(std::sqrt(double(frames))));
        out.write_image("contact_sheet.png", tooling::contact_sheet(thumbnails, columns, std::min(size.width, 240)));
    }
    out.commit();
    return 0;
}

}  // namespace sinew::viewer
