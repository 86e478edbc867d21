// sinew validate SPEC.json --golden DIR [--update] [--report DIR]
//
// Headless frame validation for one's own scenes, in the manner of Filament's render-diff.
// The spec is JSON:
//   {"cases": [{"name": "demo_walk",          // also the golden's file name: DIR/NAME.png
//               "model": "path/to/file.gltf",  // or "demo": true; relative to the spec's folder
//               "clip": "walk", "time": 0.25, "size": [320, 240], "api": "gl33",
//               "camera": "auto" | [x, y, z], "skeleton": false,
//               "cascades": 4, "lambda": 0.75, "shadow_size": 1024, "stable": true,
//               "show": "lit" | "cascades" | "shadowmaps",
//               "thresholds": {"fail": 0.016, "fail_percent": 0.5, "hard_fail": 0.25},
//               "checks": ["covers_pose", "ground_lit", "model_shadow"],
//               "golden": "other.png"}]}        // optional, instead of NAME.png
// Every case is rendered, checked (checks are semantic: "covers_pose" wants every CPU-skinned
// vertex to land on a pixel the model changed; "ground_lit" wants the ground beside the model
// lit; "model_shadow" wants the ground where the light ray through the model's centre lands
// darker than without the model), and compared with its golden through the same comparison as `sinew compare`.
// --update writes the goldens of cases whose checks pass. --report writes index.html with
// actual, golden and diff side by side. Exit 0 when every case passes, 1 when one fails.
#include "commands.hpp"
#include "progress.hpp"
#include "scene.hpp"

#include <sinew/animation/model_pose.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/tooling/image_compare.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace sinew::viewer {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Case {
    std::string name;
    SceneOptions scene;
    float time = 0.0f;
    int width = 320, height = 240;
    engine::Api api = engine::Api::gl33;
    tooling::CompareThresholds thresholds{4.0 / 255.0, 0.5, 0.25};
    std::vector<std::string> checks;
    std::string golden;
};

struct Outcome {
    std::string name;
    bool pass = false;
    std::vector<std::string> problems;
    tooling::ImageComparison comparison;
    bool has_golden = false;
    bool updated = false;
};

std::vector<Case> parse_spec(const fs::path& path) {
    std::ifstream in(path);
    if (!in) throw Error(path.string() + ": cannot read the spec");
    json spec;
    try {
        in >> spec;
    } catch (const json::exception& e) {
        throw Error(path.string() + ": not JSON (" + e.what() + ")");
    }
    if (!spec.is_object() || !spec.contains("cases") || !spec["cases"].is_array() || spec["cases"].empty())
        throw Error(path.string() + ": needs {\"cases\": [...]} with at least one case");
    std::vector<Case> cases;
    std::map<std::string, int> names;
    for (std::size_t i = 0; i < spec["cases"].size(); ++i) {
        const json& c = spec["cases"][i];
        const std::string where = path.string() + ": case " + std::to_string(i);
        try {
            Case k;
            k.name = c.at("name").get<std::string>();
            if (k.name.empty() || k.name.find_first_of("/\\") != std::string::npos)
                throw Error(where + ": 'name' must be a plain file name");
            if (names[k.name]++) throw Error(where + ": name '" + k.name + "' is used twice");
            if (c.value("demo", false)) {
                if (c.contains("model")) throw Error(where + ": give 'model' or 'demo', not both");
            } else {
                if (!c.contains("model")) throw Error(where + ": needs 'model' (a file) or \"demo\": true");
                fs::path model = c.at("model").get<std::string>();
                k.scene.model = (model.is_relative() ? path.parent_path() / model : model).string();
            }
            k.scene.clip = c.contains("clip") ? (c["clip"].is_number() ? std::to_string(c["clip"].get<int>())
                                                                        : c["clip"].get<std::string>())
                                              : "";
            k.time = c.value("time", 0.0f);
            if (c.contains("size")) {
                const auto& s = c["size"];
                if (!s.is_array() || s.size() != 2) throw Error(where + ": 'size' must be [width, height]");
                k.width = s[0].get<int>();
                k.height = s[1].get<int>();
                if (k.width < 1 || k.height < 1 || k.width > 8192 || k.height > 8192)
                    throw Error(where + ": 'size' must be 1..8192 pixels on each side");
            }
            k.api = engine::parse_api(c.value("api", std::string("gl33")));
            if (c.contains("camera") && c["camera"].is_array()) {
                const auto& v = c["camera"];
                if (v.size() != 3) throw Error(where + ": 'camera' must be \"auto\" or [x, y, z]");
                k.scene.camera = glm::vec3(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
            }
            k.scene.skeleton = c.value("skeleton", false);
            k.scene.cascades = c.value("cascades", 0);
            if (k.scene.cascades < 0 || k.scene.cascades > shadows::max_cascades)
                throw Error(where + ": 'cascades' must be 0.." + std::to_string(shadows::max_cascades));
            k.scene.lambda = c.value("lambda", k.scene.lambda);
            k.scene.shadow_size = c.value("shadow_size", k.scene.shadow_size);
            k.scene.stable = c.value("stable", true);
            k.scene.casters = c.value("casters", false);
            const std::string show = c.value("show", std::string("lit"));
            if (show == "cascades") k.scene.show = SceneOptions::Show::cascades;
            else if (show == "shadowmaps") k.scene.show = SceneOptions::Show::shadowmaps;
            else if (show != "lit") throw Error(where + ": 'show' must be lit, cascades or shadowmaps");
            if (k.scene.show != SceneOptions::Show::lit && k.scene.cascades == 0)
                throw Error(where + ": 'show': \"" + show + "\" needs \"cascades\" > 0");
            if (c.contains("thresholds")) {
                const auto& t = c["thresholds"];
                k.thresholds.fail = t.value("fail", k.thresholds.fail);
                k.thresholds.fail_percent = t.value("fail_percent", k.thresholds.fail_percent);
                k.thresholds.hard_fail = t.value("hard_fail", k.thresholds.hard_fail);
            }
            for (const auto& check : c.value("checks", json::array())) {
                const auto name = check.get<std::string>();
                if (name != "covers_pose" && name != "ground_lit" && name != "model_shadow")
                    throw Error(where + ": unknown check '" + name + "' (covers_pose, ground_lit, model_shadow)");
                if (k.scene.show == SceneOptions::Show::shadowmaps)
                    throw Error(where + ": checks look at the lit frame; a shadowmaps case has none");
                k.checks.push_back(name);
            }
            k.golden = c.value("golden", k.name + ".png");
            cases.push_back(std::move(k));
        } catch (const json::exception& e) {
            throw Error(where + ": " + e.what());
        } catch (const Error& e) {
            const std::string what = e.what();
            throw Error(what.rfind(path.string(), 0) == 0 ? what : where + ": " + what);
        }
    }
    return cases;
}

bool differs(const raster::Image& a, const raster::Image& b, int x, int y) {
    const auto* p = a.pixel(x, y);
    const auto* q = b.pixel(x, y);
    return std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 6;
}

void check_covers_pose(const Case& k, const Scene& scene, const raster::Image& frame, const raster::Image& background,
                       Outcome& outcome) {
    // Where the CPU reference puts each vertex the GPU frame must show the model: a pixel
    // (or, on the silhouette's edge, a neighbour) that differs from the frame without it.
    std::size_t inside = 0, covered = 0;
    for (const auto& mesh : animation::pose_model(scene.model(), scene.clip(), k.time)) {
        for (const auto& p : mesh.positions) {
            const glm::vec2 pixel = scene.project(p, k.width, k.height);
            const int x = int(std::floor(pixel.x)), y = int(std::floor(pixel.y));
            if (x < 1 || y < 1 || x >= k.width - 1 || y >= k.height - 1) continue;
            ++inside;
            bool hit = false;
            for (int dy = -1; dy <= 1 && !hit; ++dy)
                for (int dx = -1; dx <= 1 && !hit; ++dx) hit = differs(frame, background, x + dx, y + dy);
            covered += hit;
        }
    }
    if (inside == 0) {
        outcome.problems.push_back("covers_pose: no vertex of the pose lands inside the frame");
    } else if (covered < inside) {
        outcome.problems.push_back("covers_pose: " + std::to_string(inside - covered) + " of " +
                                   std::to_string(inside) + " projected vertices land where the frame shows no model");
    }
}

void check_ground_lit(const Case& k, const Scene& scene, const raster::Image& frame, Outcome& outcome) {
    // A ground point beside the model's feet, on the camera's right (the light's side).
    const auto& b = scene.bounds();
    const auto camera = scene.camera();
    glm::vec3 forward = b.center() - camera.position;
    forward.y = 0.0f;
    forward = glm::length(forward) > 1e-6f ? glm::normalize(forward) : glm::vec3(0, 0, -1);
    const glm::vec3 right = glm::cross(forward, glm::vec3(0, 1, 0));
    const glm::vec3 point = glm::vec3(b.center().x, b.min.y, b.center().z) + right * b.radius() * 0.8f -
                            forward * b.radius() * 0.3f;
    const glm::vec2 pixel = scene.project(point, k.width, k.height);
    const int x = int(pixel.x), y = int(pixel.y);
    if (x < 0 || y < 0 || x >= k.width || y >= k.height) {
        outcome.problems.push_back("ground_lit: the ground point in front of the model is outside the frame");
        return;
    }
    const auto* p = frame.pixel(x, y);
    const double luminance = (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0;
    // The ground's checker is about 0.5-0.65 bright; ambient alone gives about a quarter of it.
    if (luminance < 0.25)
        outcome.problems.push_back("ground_lit: the ground at (" + std::to_string(x) + ", " + std::to_string(y) +
                                   ") is dark (luminance " + std::to_string(luminance) + ")");
}

void check_model_shadow(const Case& k, const Scene& scene, const raster::Image& frame, const raster::Image& background,
                        Outcome& outcome) {
    if (!scene.has_shadows()) {
        outcome.problems.push_back("model_shadow: the case has no shadows (\"cascades\": 0)");
        return;
    }
    const auto& b = scene.bounds();
    const glm::vec3 direction = scene.cascades().light_direction;
    if (direction.y > -1e-3f) {
        outcome.problems.push_back("model_shadow: the light does not shine down");
        return;
    }
    const glm::vec3 center = b.center();
    const glm::vec3 ground = center + direction * ((center.y - b.min.y) / -direction.y);
    const glm::vec2 pixel = scene.project(ground, k.width, k.height);
    const int x = int(pixel.x), y = int(pixel.y);
    if (x < 0 || y < 0 || x >= k.width || y >= k.height) {
        outcome.problems.push_back("model_shadow: where the model's shadow falls is outside the frame");
        return;
    }
    const auto luminance = [](const std::uint8_t* p) { return (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0; };
    const double with = luminance(frame.pixel(x, y)), without = luminance(background.pixel(x, y));
    if (with > without - 0.08)
        outcome.problems.push_back("model_shadow: the ground at (" + std::to_string(x) + ", " + std::to_string(y) +
                                   ") is not darker with the model (" + std::to_string(with) + " against " +
                                   std::to_string(without) + ")");
}

std::string html_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

void write_report(const fs::path& folder, const std::vector<Outcome>& outcomes) {
    std::ostringstream html;
    html << "<!doctype html><meta charset=utf-8><title>sinew validate</title>\n"
            "<style>body{font:14px sans-serif;background:#222;color:#ddd}img{max-width:32vw;image-rendering:pixelated}"
            "td{vertical-align:top;padding:4px}.pass{color:#7d7}.fail{color:#f77}</style>\n<h1>sinew validate</h1>\n<table>\n"
            "<tr><th>case</th><th>actual</th><th>golden</th><th>diff (x8)</th></tr>\n";
    for (const auto& o : outcomes) {
        html << "<tr><td><b class=" << (o.pass ? "pass>PASS" : "fail>FAIL") << "</b> " << html_escape(o.name);
        if (o.has_golden) {
            html << "<br>max error " << o.comparison.max_error << "<br>mean error " << o.comparison.mean_error
                 << "<br>PSNR " << o.comparison.psnr << " dB<br>failing " << o.comparison.failing_pixels << " of "
                 << o.comparison.pixels;
        }
        for (const auto& p : o.problems) html << "<br>" << html_escape(p);
        const std::string n = html_escape(o.name);
        html << "</td><td><img src=\"" << n << ".actual.png\"></td><td>"
             << (o.has_golden ? "<img src=\"" + n + ".golden.png\">" : "no golden") << "</td><td>"
             << (o.has_golden ? "<img src=\"" + n + ".diff.png\">" : "") << "</td></tr>\n";
    }
    html << "</table>\n";
    const fs::path index = folder / "index.html", partial = folder / "index.html.partial";
    {
        std::ofstream out(partial);
        out << html.str();
        if (!out) throw Error("--report: cannot write " + index.string());
    }
    fs::rename(partial, index);
}

}  // namespace

int validate_command(cli::Args& args) {
    const auto golden_text = args.value("--golden");
    const bool update = args.flag("--update");
    const auto report_text = args.value("--report");
    const auto shader_folder = args.value("--shaders");
    const auto spec_text = args.positional();
    args.finish();
    if (!spec_text) throw Error("needs a SPEC.json");
    if (!golden_text) throw Error("--golden DIR is required");
    const auto cases = parse_spec(*spec_text);
    const fs::path golden_folder(*golden_text);
    std::error_code ec;
    if (update) fs::create_directories(golden_folder, ec);
    if (!fs::is_directory(golden_folder)) throw Error("--golden: " + golden_folder.string() + " is not a folder");
    std::optional<fs::path> report;
    if (report_text) {
        report = fs::path(*report_text);
        fs::create_directories(*report, ec);
        if (ec) throw Error("--report: cannot create " + report->string() + " (" + ec.message() + ")");
    }

    const engine::ShaderLibrary shaders(shader_folder ? fs::path(*shader_folder) : fs::path());
    std::map<engine::Api, std::unique_ptr<engine::Context>> contexts;
    std::vector<Outcome> outcomes;
    const Progress progress("validate", int(cases.size()));
    for (const auto& k : cases) {
        auto& context = contexts[k.api];
        if (!context) {
            engine::ContextDesc desc;
            desc.api = k.api;
            context = platform::create_headless_context(desc);
        }
        context->make_current();
        Outcome o;
        o.name = k.name;
        Scene scene(*context, shaders, k.scene);
        engine::RenderTarget target(k.width, k.height);
        target.bind();
        scene.draw(k.time, k.width, k.height);
        const raster::Image frame = k.scene.show == SceneOptions::Show::shadowmaps ? scene.shadow_maps_image(k.height / 2)
                                                                                   : target.read();
        const int errors_before = context->error_count();
        if (!k.checks.empty()) {
            scene.set_model_visible(false);
            target.bind();
            scene.draw(k.time, k.width, k.height);
            const raster::Image background = target.read();
            for (const auto& check : k.checks) {
                if (check == "covers_pose") check_covers_pose(k, scene, frame, background, o);
                if (check == "ground_lit") check_ground_lit(k, scene, frame, o);
                if (check == "model_shadow") check_model_shadow(k, scene, frame, background, o);
            }
        }
        if (context->check_errors("validate " + k.name) > errors_before || context->error_count() > 0)
            o.problems.push_back(std::to_string(context->error_count()) + " GL errors");

        const fs::path golden = golden_folder / k.golden;
        if (update && o.problems.empty()) {
            engine::save_image(frame, golden);
            o.updated = true;
        }
        if (fs::exists(golden)) {
            const raster::Image expected = engine::load_image(golden);
            o.has_golden = true;
            if (expected.width != frame.width || expected.height != frame.height) {
                o.problems.push_back("golden " + golden.string() + " is " + std::to_string(expected.width) + "x" +
                                     std::to_string(expected.height) + ", the frame " + std::to_string(frame.width) +
                                     "x" + std::to_string(frame.height));
                o.has_golden = false;
            } else {
                o.comparison = tooling::compare_images(frame, expected, k.thresholds);
                if (!tooling::passes(o.comparison, k.thresholds))
                    o.problems.push_back("differs from the golden: " + std::to_string(o.comparison.failing_pixels) +
                                         " pixels above " + std::to_string(k.thresholds.fail) + ", max error " +
                                         std::to_string(o.comparison.max_error));
                if (report) {
                    engine::save_image(expected, *report / (k.name + ".golden.png"));
                    engine::save_image(tooling::difference_image(frame, expected), *report / (k.name + ".diff.png"));
                }
            }
        } else {
            o.problems.push_back("no golden " + golden.string() + " (--update writes it)");
        }
        if (report) engine::save_image(frame, *report / (k.name + ".actual.png"));
        o.pass = o.problems.empty();
        std::printf("%s %s", o.pass ? "PASS" : "FAIL", k.name.c_str());
        if (o.has_golden)
            std::printf("  max %.4f  mean %.5f  PSNR %.1f dB  failing %zu/%zu", o.comparison.max_error,
                        o.comparison.mean_error, o.comparison.psnr, o.comparison.failing_pixels, o.comparison.pixels);
        if (o.updated) std::printf("  (golden written)");
        std::printf("\n");
        for (const auto& p : o.problems) std::printf("     %s\n", p.c_str());
        outcomes.push_back(std::move(o));
        progress.step(int(outcomes.size()));
    }
    if (report) write_report(*report, outcomes);
    int failed = 0;
    for (const auto& o : outcomes) failed += !o.pass;
    std::printf("%d passed, %d failed\n", int(outcomes.size()) - failed, failed);
    return failed ? 1 : 0;
}

}  // namespace sinew::viewer
