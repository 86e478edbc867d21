// sinew cascades: where the cascade splits fall and what each cascade's light box is, for a
// camera at the origin looking down -Z or the demo scene's (text, --json, a labelled top-down
// --diagram PNG, and the --report folder: an HTML page, its PNGs and the JSON).
#include "commands.hpp"
#include "../common/output_folder.hpp"
#include "scene.hpp"

#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/shadows/cascade_report.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_map.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sinew::viewer {

namespace {

// The demo scene's camera, light and bounds at a time, as `sinew render --demo --cascades 4`
// frames them (a headless context draws one frame so the scene places itself).
struct DemoView {
    shadows::CascadeCamera camera;
    glm::vec3 light{0.0f, -1.0f, 0.0f};
    shadows::Aabb bounds;
};

DemoView demo_view(float time, cli::Size size) {
    auto context = platform::create_headless_context({});
    const engine::ShaderLibrary shaders;
    SceneOptions options;
    options.clip = "walk";
    options.cascades = 4;
    Scene scene(*context, shaders, options);
    engine::RenderTarget target(64, 64);
    target.bind();
    scene.draw(time, size.width, size.height);
    DemoView view;
    view.camera = shadows::cascade_camera(scene.camera(), float(size.width) / float(size.height));
    view.light = scene.cascades().light_direction;
    view.bounds = scene.scene_bounds();
    return view;
}

void write_report(const shadows::CascadeReport& report, samples::OutputFolder& folder) {
    folder.write_text(shadows::report_json, report.json);
    const std::pair<const char*, const raster::Image*> images[] = {{shadows::report_top_view, &report.top_view},
                                                                   {shadows::report_side_view, &report.side_view},
                                                                   {shadows::report_texel_plot, &report.texel_plot},
                                                                   {shadows::report_aliasing_plot, &report.aliasing_plot},
                                                                   {shadows::report_top_view_near, &report.top_view_near},
                                                                   {shadows::report_side_view_near, &report.side_view_near}};
    for (const auto& [name, image] : images)
        if (!image->empty()) folder.write_image(name, *image);
    folder.write_text(shadows::report_page, report.html);
    folder.commit();
}

}  // namespace

int cascades_command(cli::Args& args) {
    const auto near_text = args.value("--near");
    const auto far_text = args.value("--far");
    const auto count_text = args.value("--count");
    const auto lambda_text = args.value("--lambda");
    const auto fov_text = args.value("--fov");
    const auto aspect_text = args.value("--aspect");
    const auto light_text = args.value("--light-dir");
    const auto resolution_text = args.value("--resolution");
    const auto splits_text = args.value("--splits");
    const auto diagram = args.value("--diagram");
    const auto report_dir = args.value("--report");
    const auto bounds_text = args.value("--bounds");
    const auto time_text = args.value("--time");
    const auto size_text = args.value("--size");
    const bool json = args.flag("--json");
    const bool unstable = args.flag("--unstable");
    const bool depth_fit = args.flag("--depth-fit");
    const bool demo = args.flag("--demo");
    if (auto extra = args.positional()) throw Error("unexpected argument '" + *extra + "'");
    args.finish();
    if (demo && (near_text || far_text || fov_text || aspect_text || light_text || bounds_text))
        throw Error("--demo: the demo scene gives the camera, light and bounds (no --near/--far/--fov/--aspect/"
                    "--light-dir/--bounds)");
    if (!demo && time_text) throw Error("--time: only with --demo");
    if (report_dir && report_dir->empty()) throw Error("--report: needs a folder");
    const cli::Size size = cli::parse_size("--size", size_text.value_or("1280x720"));

    shadows::CascadeCamera camera;  // at the origin, looking down -Z
    camera.near_plane = float(cli::parse_double("--near", near_text.value_or("0.5")));
    camera.far_plane = float(cli::parse_double("--far", far_text.value_or("200")));
    camera.fov_y_degrees = float(cli::parse_double("--fov", fov_text.value_or("60")));
    camera.aspect = float(cli::parse_double("--aspect", aspect_text.value_or(size_text ? std::to_string(double(size.width) / size.height) : "1.7777778")));
    if (!(camera.near_plane > 0)) throw Error("--near: must be greater than 0");
    if (!(camera.far_plane > camera.near_plane)) throw Error("--far: must be greater than --near");
    if (!(camera.fov_y_degrees > 0 && camera.fov_y_degrees < 180)) throw Error("--fov: must be inside (0, 180) degrees");
    if (!(camera.aspect > 0)) throw Error("--aspect: must be greater than 0");

    shadows::CascadeSettings settings;
    settings.count = cli::parse_int("--count", count_text.value_or("4"), 1, shadows::max_cascades);
    settings.lambda = float(cli::parse_double("--lambda", lambda_text.value_or("0.75")));
    if (!(settings.lambda >= 0 && settings.lambda <= 1)) throw Error("--lambda: '" + *lambda_text + "' is outside 0..1");
    settings.resolution = cli::parse_int("--resolution", resolution_text.value_or("2048"), 16, 8192);
    settings.stable = !unstable;
    settings.depth_fit = depth_fit;
    if (splits_text) {
        const auto values = cli::parse_numbers("--splits", *splits_text, std::size_t(settings.count) + 1);
        settings.use_split_override = true;
        for (std::size_t i = 0; i < values.size(); ++i) settings.split_override[i] = float(values[i]);
    }
    if (const std::string problem = settings.validate(); !problem.empty()) throw Error(problem);

    glm::vec3 light(-0.4f, -1.0f, -0.3f);
    if (light_text) {
        const auto v = cli::parse_numbers("--light-dir", *light_text, 3);
        light = glm::vec3(float(v[0]), float(v[1]), float(v[2]));
        if (!(glm::length(light) > 1e-6f)) throw Error("--light-dir: '" + *light_text + "' has no direction");
    }
    shadows::Aabb bounds;
    if (bounds_text) {
        const auto v = cli::parse_numbers("--bounds", *bounds_text, 6);
        bounds.min = glm::vec3(float(v[0]), float(v[1]), float(v[2]));
        bounds.max = glm::vec3(float(v[3]), float(v[4]), float(v[5]));
        if (bounds.empty()) throw Error("--bounds: '" + *bounds_text + "' is not min x,y,z then max x,y,z");
    }
    const float time = time_text ? float(cli::parse_double("--time", *time_text)) : 0.5f;
    if (!std::isfinite(time)) throw Error("--time: must be finite");
    if (depth_fit && !demo && bounds.empty())
        throw Error("--depth-fit: needs the scene's box (--bounds MINX,MINY,MINZ,MAXX,MAXY,MAXZ) or --demo");
    if (demo) {
        const DemoView view = demo_view(time, size);
        camera = view.camera;
        light = view.light;
        bounds = view.bounds;
    }
    if (settings.use_split_override && depth_fit) throw Error("--depth-fit: not with --splits (they fix the splits)");
    const shadows::CascadeSet set = shadows::compute_cascades(settings, camera, light, bounds);
    if (set.count == 0) throw Error("the cascades could not be fitted to this camera");

    // The pictures first: a bad --diagram or --report path fails before anything is printed,
    // the report's folder is proved writable before the diagram is written, and a report that
    // fails after it takes the diagram away again.
    std::optional<samples::OutputFolder> folder;
    if (report_dir) folder.emplace(*report_dir, "--report");
    if (diagram) engine::save_image(shadows::cascade_top_view(set, camera, light, bounds, 900), *diagram);
    if (report_dir) try {
        shadows::CascadeReportInput input;
        input.settings = settings;
        input.camera = camera;
        input.light_direction = light;
        input.scene_bounds = bounds;
        input.screen_height = size.height;
        char title[256];
        std::snprintf(title, sizeof title, "%s: near %g, far %g, %d cascades, lambda %g%s, %d texels, %s, %dx%d pixels",
                      demo ? "the demo scene (sinew cascades --demo)" : "a camera at the origin looking down -Z",
                      double(camera.near_plane), double(camera.far_plane), settings.count, double(settings.lambda),
                      depth_fit ? " depth-fitted" : "", settings.resolution, settings.stable ? "stable" : "unstable",
                      size.width, size.height);
        input.title = title;
        write_report(shadows::cascade_report(input), *folder);
    } catch (...) {
        std::error_code ec;
        if (diagram) std::filesystem::remove(*diagram, ec);
        throw;
    }
    if (json) {
        std::fputs(shadows::cascades_json(set).c_str(), stdout);
    } else {
        std::printf("%s: fov %g deg, aspect %g, near %g, far %g\n",
                    demo ? "the demo scene's camera" : "camera at the origin looking down -Z", double(camera.fov_y_degrees), double(camera.aspect), double(camera.near_plane),
                    double(camera.far_plane));
        std::printf("light direction (%g, %g, %g), %d cascades, lambda %g, %dx%d texels, %s\n", double(set.light_direction.x),
                    double(set.light_direction.y), double(set.light_direction.z), set.count, double(settings.lambda),
                    settings.resolution, settings.resolution, settings.stable ? "stable" : "unstable (tight fit)");
        std::fputs(shadows::cascades_text(set).c_str(), stdout);
    }
    if (diagram && !json) std::printf("diagram written to %s\n", diagram->c_str());
    if (report_dir && !json) std::printf("report written to %s/%s\n", report_dir->c_str(), shadows::report_page);
    return 0;
}

}  // namespace sinew::viewer
