// sinew cascades: where the cascade splits fall and what each cascade's light box is, for a
// camera at the origin looking down -Z (text, --json, and a top-down --diagram PNG).
#include "commands.hpp"

#include <sinew/engine/image.hpp>
#include <sinew/shadows/cascade_report.hpp>
#include <sinew/shadows/cascades.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <cstdio>
#include <string>

namespace sinew::viewer {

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
    const bool json = args.flag("--json");
    const bool unstable = args.flag("--unstable");
    if (auto extra = args.positional()) throw Error("unexpected argument '" + *extra + "'");
    args.finish();

    shadows::CascadeCamera camera;  // at the origin, looking down -Z
    camera.near_plane = float(cli::parse_double("--near", near_text.value_or("0.5")));
    camera.far_plane = float(cli::parse_double("--far", far_text.value_or("200")));
    camera.fov_y_degrees = float(cli::parse_double("--fov", fov_text.value_or("60")));
    camera.aspect = float(cli::parse_double("--aspect", aspect_text.value_or("1.7777778")));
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
    const shadows::CascadeSet set = shadows::compute_cascades(settings, camera, light);

    // The picture first: a bad --diagram path fails before anything is printed.
    if (diagram) engine::save_image(shadows::cascade_diagram(set, camera, 800, 800), *diagram);
    if (json) {
        std::fputs(shadows::cascades_json(set).c_str(), stdout);
    } else {
        std::printf("camera at the origin looking down -Z: fov %g deg, aspect %g, near %g, far %g\n",
                    double(camera.fov_y_degrees), double(camera.aspect), double(camera.near_plane),
                    double(camera.far_plane));
        std::printf("light direction (%g, %g, %g), %d cascades, lambda %g, %dx%d texels, %s\n", double(set.light_direction.x),
                    double(set.light_direction.y), double(set.light_direction.z), set.count, double(settings.lambda),
                    settings.resolution, settings.resolution, settings.stable ? "stable" : "unstable (tight fit)");
        std::fputs(shadows::cascades_text(set).c_str(), stdout);
    }
    if (diagram && !json) std::printf("diagram written to %s\n", diagram->c_str());
    return 0;
}

}  // namespace sinew::viewer
