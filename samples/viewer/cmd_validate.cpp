// sinew validate SPEC.json --golden DIR [--update] [--report DIR]
//
// Headless frame validation for one's own scenes, in the manner of Filament's render-diff.
// The spec is JSON:
//   {"cases": [{"name": "demo_walk",          // also the golden's file name: DIR/NAME.png
//               "model": "path/to/file.gltf",  // or "demo": true; relative to the spec's folder
//               "clip": "walk", "time": 0.25, "size": [320, 240], "api": "gl33",
//               "camera": "auto" | [x, y, z], "skeleton": false, "skinning": "linear" | "dq",
//               "cascades": 4, "lambda": 0.75, "shadow_size": 1024, "stable": true,
//               "show": "lit" | "cascades" | "shadowmaps",
//               "thresholds": {"fail": 0.016, "fail_percent": 0.5, "hard_fail": 0.25},
//               "checks": ["covers_pose", "ground_lit", "model_shadow"],
//               "golden": "other.png"}]}        // optional, instead of NAME.png; inside DIR
// Keys not listed here, text after the JSON and numbers out of range are refused, so a typo
// is an error rather than a default.
// Every case is rendered, checked (checks are semantic: "covers_pose" wants every CPU-skinned
// vertex to land on a pixel the model changed; "ground_lit" wants the ground beside the model
// lit; "model_shadow" wants the ground where the light ray through the model's centre lands
// darker than without the model), and compared with its golden through the same comparison as `sinew compare`.
// --update writes the goldens of cases whose checks pass. --report writes index.html: the
// summary (passed, failed, the worst case's measure against its limit), an index, then each case
// (failures first, the worst first) with golden, actual and a heat-map diff side by side, its
// thresholds and every measured value; the PNGs beside it. Exit 0 when every case passes, 1 when
// one fails.
#include "commands.hpp"
#include "model_file.hpp"
#include "progress.hpp"
#include "../common/output_folder.hpp"
#include "scene.hpp"

#include <sinew/animation/model_pose.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/tooling/image_compare.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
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

// One measured value against its limit: a golden comparison's or a semantic check's.
struct Measure {
    std::string source;  // "golden" or the check's name
    std::string what;
    double value = 0, limit = 0;
    bool at_most = true;  // passes when value <= limit, else when value >= limit
    std::string unit;

    bool pass() const { return at_most ? value <= limit : value >= limit; }
    // How much of the allowance the value uses; past 1 it fails.
    double load() const {
        if (at_most) return limit > 0 ? value / limit : (value > 0 ? HUGE_VAL : 0.0);
        return value > 0 ? limit / value : HUGE_VAL;
    }
};

struct Outcome {
    const Case* spec = nullptr;
    bool pass = false;
    std::vector<Measure> measures;
    std::vector<std::string> problems;  // what fails without a number: no golden, GL errors, ...
    tooling::ImageComparison comparison;
    bool has_golden = false;
    bool updated = false;
    raster::Image actual, golden, diff;  // kept for --report

    double load() const {
        double worst = problems.empty() ? 0.0 : HUGE_VAL;
        for (const auto& m : measures) worst = std::max(worst, m.load());
        return worst;
    }
};

std::string number(double v) {
    if (std::isinf(v)) return "inf";
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", v);
    return text;
}

std::string measured(const Measure& m) { return number(m.value) + m.unit; }
std::string limit_text(const Measure& m) { return (m.at_most ? "at most " : "at least ") + number(m.limit) + m.unit; }

// The measure (or problem) that makes the case fail, or brings it nearest its limit.
std::string worst_of(const Outcome& o) {
    if (!o.problems.empty()) return o.problems.front();
    const Measure* worst = nullptr;
    for (const auto& m : o.measures)
        if (!worst || m.load() > worst->load()) worst = &m;
    if (!worst) return "nothing measured";
    return worst->source + ": " + worst->what + " = " + measured(*worst) + " (" + limit_text(*worst) + ")";
}

std::vector<Case> parse_spec(const fs::path& path) {
    if (fs::is_directory(path)) throw Error(path.string() + ": is a folder, not a spec file");
    std::ifstream in(path);
    if (!in) throw Error(path.string() + ": cannot read the spec");
    json spec;
    try {
        spec = json::parse(in);  // strict: nothing after the spec
    } catch (const json::exception& e) {
        throw Error(path.string() + ": not JSON (" + e.what() + ")");
    }
    if (!spec.is_object() || !spec.contains("cases") || !spec["cases"].is_array() || spec["cases"].empty())
        throw Error(path.string() + ": needs {\"cases\": [...]} with at least one case");
    for (const auto& [key, value] : spec.items())
        if (key != "cases") throw Error(path.string() + ": unknown key '" + key + "' (the spec holds \"cases\")");
    std::vector<Case> cases;
    std::map<std::string, int> names;
    for (std::size_t i = 0; i < spec["cases"].size(); ++i) {
        const json& c = spec["cases"][i];
        const std::string where = path.string() + ": case " + std::to_string(i);
        try {
            if (!c.is_object()) throw Error(where + ": not an object");
            static const std::set<std::string> known = {"name",     "demo",   "model",   "clip",     "time",   "size",
                                                        "api",      "camera", "skeleton", "skinning", "cascades",
                                                        "lambda",   "shadow_size", "stable", "casters", "show",
                                                        "thresholds", "checks", "golden"};
            for (const auto& [key, value] : c.items())
                if (!known.count(key)) throw Error(where + ": unknown key '" + key + "'");
            // A whole number in range (a JSON number converted to int as is wraps: 1e30 read
            // as -2147483648).
            const auto whole = [&](const json& v, const char* key, int lo, int hi) {
                if (!v.is_number() || !(v.get<double>() >= lo && v.get<double>() <= hi) ||
                    v.get<double>() != std::floor(v.get<double>()))
                    throw Error(where + ": '" + key + "' must be a whole number " + std::to_string(lo) + ".." +
                                std::to_string(hi));
                return v.get<int>();
            };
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
            k.scene.clip = c.contains("clip") ? (c["clip"].is_number() ? std::to_string(whole(c["clip"], "clip", 0, 1 << 20))
                                                                        : c["clip"].get<std::string>())
                                              : "";
            if (c.contains("clip") && k.scene.clip.empty()) throw Error(where + ": 'clip' is empty");
            k.time = c.value("time", 0.0f);
            if (c.contains("size")) {
                const auto& s = c["size"];
                if (!s.is_array() || s.size() != 2) throw Error(where + ": 'size' must be [width, height]");
                k.width = whole(s[0], "size", 1, 8192);
                k.height = whole(s[1], "size", 1, 8192);
            }
            k.api = engine::parse_api(c.value("api", std::string("gl33")));
            if (c.contains("camera") && !c["camera"].is_array() && c["camera"] != "auto")
                throw Error(where + ": 'camera' must be \"auto\" or [x, y, z]");
            if (c.contains("camera") && c["camera"].is_array()) {
                const auto& v = c["camera"];
                if (v.size() != 3) throw Error(where + ": 'camera' must be \"auto\" or [x, y, z]");
                k.scene.camera = glm::vec3(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
            }
            k.scene.skeleton = c.value("skeleton", false);
            k.scene.skinning = parse_skinning(where + ": 'skinning'", c.value("skinning", std::string("linear")));
            if (c.contains("cascades")) k.scene.cascades = whole(c["cascades"], "cascades", 0, shadows::max_cascades);
            k.scene.lambda = c.value("lambda", k.scene.lambda);
            if (!(k.scene.lambda >= 0.0f && k.scene.lambda <= 1.0f))
                throw Error(where + ": 'lambda' must be 0..1");
            if (c.contains("shadow_size")) k.scene.shadow_size = whole(c["shadow_size"], "shadow_size", 16, 8192);
            k.scene.stable = c.value("stable", true);
            for (const char* key : {"lambda", "shadow_size", "stable"})
                if (c.contains(key) && k.scene.cascades == 0)
                    throw Error(where + ": '" + key + "' only with \"cascades\" > 0 (without it the frame has no shadows)");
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
                for (const auto& [key, value] : t.items())
                    if (key != "fail" && key != "fail_percent" && key != "hard_fail")
                        throw Error(where + ": unknown threshold '" + key + "' (fail, fail_percent, hard_fail)");
                if (const std::string problem = tooling::thresholds_problem(k.thresholds); !problem.empty())
                    throw Error(where + ": 'thresholds': " + problem);
            }
            if (c.contains("checks") && !c["checks"].is_array()) throw Error(where + ": 'checks' must be a list");
            for (const auto& check : c.value("checks", json::array())) {
                const auto name = check.get<std::string>();
                if (name != "covers_pose" && name != "ground_lit" && name != "model_shadow")
                    throw Error(where + ": unknown check '" + name + "' (covers_pose, ground_lit, model_shadow)");
                if (k.scene.show == SceneOptions::Show::shadowmaps)
                    throw Error(where + ": checks look at the lit frame; a shadowmaps case has none");
                k.checks.push_back(name);
            }
            k.golden = c.value("golden", k.name + ".png");
            // Inside --golden: --update writes it.
            const fs::path golden(k.golden);
            if (k.golden.empty() || golden.has_root_path() ||
                std::any_of(golden.begin(), golden.end(), [](const fs::path& part) { return part == ".."; }))
                throw Error(where + ": 'golden' must be a file name inside the --golden folder");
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
    for (const auto& mesh : animation::pose_model(scene.model(), scene.clip(), k.time, k.scene.skinning)) {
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
        return;
    }
    outcome.measures.push_back({"covers_pose",
                                "vertices (of " + std::to_string(inside) + " in the frame) where it shows no model",
                                double(inside - covered), 0.0, true, ""});
}

double luminance(const std::uint8_t* p) { return (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0; }

std::string at(int x, int y) { return "(" + std::to_string(x) + ", " + std::to_string(y) + ")"; }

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
    // The ground's checker is about 0.5-0.65 bright; ambient alone gives about a quarter of it.
    outcome.measures.push_back(
        {"ground_lit", "luminance of the ground beside the model at " + at(x, y), luminance(frame.pixel(x, y)), 0.25, false, ""});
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
    const double with = luminance(frame.pixel(x, y)), without = luminance(background.pixel(x, y));
    outcome.measures.push_back({"model_shadow",
                                "luminance the model's shadow takes off the ground at " + at(x, y) + " (" +
                                    number(without) + " without it)",
                                without - with, 0.08, false, ""});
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

// Plain file names may still hold characters a URL reads otherwise ('#', '?', '%', spaces).
std::string url_escape(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
        if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
            out += char(c);
        } else {
            char hex[4];
            std::snprintf(hex, sizeof hex, "%%%02X", c);
            out += hex;
        }
    }
    return out;
}

std::string css(raster::Color c) {
    return "rgb(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + ")";
}

// The diff's colours for a case's thresholds, sampled from the function that paints it.
std::string diff_legend(const tooling::CompareThresholds& t) {
    const auto color = [&](double e) { return css(tooling::difference_color(e, t)); };
    const double ramp = std::max(t.hard_fail, t.fail);
    std::ostringstream html;
    html << "<span class=key><i style=\"background:" << color(1.0 / 255.0) << "\"></i>up to " << number(t.fail)
         << "</span> <span class=key><i class=bar style=\"background:linear-gradient(90deg," << color(t.fail + 1e-9)
         << "," << color(t.fail + (ramp - t.fail) * 0.5) << "," << color(ramp) << ")\"></i>to " << number(t.hard_fail)
         << "</span> <span class=key><i style=\"background:" << color(ramp + 1e-6) << "\"></i>past</span>";
    return html.str();
}

std::string describe(const Case& k) {
    std::ostringstream d;
    d << engine::api_name(k.api) << ", " << k.width << "x" << k.height << ", "
      << (k.scene.model.empty() ? std::string("demo") : fs::path(k.scene.model).filename().string());
    if (!k.scene.clip.empty()) d << " '" << k.scene.clip << "'";
    d << " at " << number(k.time) << " s";
    if (k.scene.cascades > 0) d << ", " << k.scene.cascades << (k.scene.cascades == 1 ? " shadow map" : " cascades");
    if (k.scene.show == SceneOptions::Show::cascades) d << ", cascade tint";
    if (k.scene.show == SceneOptions::Show::shadowmaps) d << ", shadow maps";
    if (k.scene.skeleton) d << ", skeleton";
    if (k.scene.skinning == animation::SkinningMethod::dual_quaternion) d << ", dual-quaternion skinning";
    return d.str();
}

// Failures first, the worst first; then the passes in the spec's order.
std::vector<const Outcome*> report_order(const std::vector<Outcome>& outcomes) {
    std::vector<const Outcome*> order;
    for (const auto& o : outcomes) order.push_back(&o);
    std::stable_sort(order.begin(), order.end(), [](const Outcome* a, const Outcome* b) {
        if (a->pass != b->pass) return !a->pass;
        return !a->pass && a->load() > b->load();
    });
    return order;
}

std::string summary_line(const std::vector<Outcome>& outcomes) {
    int failed = 0;
    for (const auto& o : outcomes) failed += !o.pass;
    const Outcome* worst = &outcomes.front();
    for (const auto& o : outcomes)
        if (o.pass < worst->pass || (o.pass == worst->pass && o.load() > worst->load())) worst = &o;
    return std::to_string(int(outcomes.size()) - failed) + " passed, " + std::to_string(failed) + " failed; " +
           (failed ? "worst: " : "nearest its limit: ") + worst->spec->name + ": " + worst_of(*worst);
}

void write_report(samples::OutputFolder& folder, const fs::path& spec, const fs::path& goldens,
                  const std::vector<Outcome>& outcomes) {
    int failed = 0;
    for (const auto& o : outcomes) failed += !o.pass;
    const auto order = report_order(outcomes);
    const std::string summary = summary_line(outcomes);

    std::ostringstream html;
    html << "<!doctype html><meta charset=utf-8><title>sinew validate: " << html_escape(summary) << "</title>\n"
         << "<style>body{font:14px/1.35 sans-serif;background:#1d1d1d;color:#ddd;margin:12px;max-width:1256px}"
            "h1{font-size:20px;margin:0 0 6px}h2{font-size:15px;margin:0 0 6px}a{color:#9cf}"
            ".pass{color:#7d7}.fail{color:#f77}.summary{font-size:16px;padding:8px;border-radius:4px}"
            ".summary.fail{background:#4a1c1c;color:#fdd}.summary.pass{background:#1c3a1c;color:#dfd}"
            "table{border-collapse:collapse}td,th{padding:2px 8px;text-align:left;vertical-align:top}"
            "th{color:#aaa;font-weight:normal}tr.fail td{color:#f99}.num{text-align:right;font-variant-numeric:tabular-nums}"
            ".index td{border-top:1px solid #333}.case{border-top:2px solid #444;padding:10px 0}.case.fail{border-color:#a44}"
            ".row{display:flex;gap:8px;flex-wrap:wrap}figure{margin:0;width:260px}figure img{width:100%;display:block;"
            "image-rendering:pixelated;background:#000}figcaption{color:#aaa;font-size:12px}"
            ".facts{flex:1;min-width:300px}.facts td{font-size:13px}.facts td+td{white-space:nowrap}.key{white-space:nowrap}"
            ".key i{display:inline-block;width:12px;height:12px;vertical-align:-2px;margin-right:3px}.key i.bar{width:36px}"
            "ul{margin:4px 0;padding-left:18px;color:#f99}.info{color:#999;font-size:12px;margin:4px 0}</style>\n";
    html << "<h1>sinew validate</h1>\n<p class=\"summary " << (failed ? "fail" : "pass") << "\">" << html_escape(summary)
         << "</p>\n<p>" << outcomes.size() << " cases of <code>" << html_escape(spec.string()) << "</code> against <code>"
         << html_escape(goldens.string())
         << "</code>. Failures come first, the worst first, then the passes in the spec's order; an image opens at "
            "full size.<br>The diff is a heat map of each pixel's largest channel difference (0 to 1) on the case's "
            "own thresholds: the golden dimmed where equal, blue up to <i>fail</i> (tolerated), yellow to red from "
            "<i>fail</i> to <i>hard fail</i> (a failing pixel), magenta past <i>hard fail</i>.</p>\n";

    html << "<table class=index><tr><th></th><th>case</th><th class=num>pixels failing</th><th class=num>max error</th>"
            "<th>checks</th><th>worst</th></tr>\n";
    for (const Outcome* o : order) {
        const std::string n = html_escape(o->spec->name);
        html << "<tr><td class=" << (o->pass ? "pass>PASS" : "fail>FAIL") << "</td><td><a href=\"#case-"
             << url_escape(o->spec->name) << "\">" << n << "</a></td>";
        if (o->has_golden)
            html << "<td class=num>" << number(tooling::failing_percent(o->comparison)) << "% / "
                 << number(o->spec->thresholds.fail_percent) << "%</td><td class=num>" << number(o->comparison.max_error)
                 << " / " << number(o->spec->thresholds.hard_fail) << "</td>";
        else
            html << "<td></td><td></td>";
        int checks_failed = 0, checks = 0;
        for (const auto& m : o->measures)
            if (m.source != "golden") checks_failed += !m.pass(), ++checks;
        html << "<td>" << (checks ? std::to_string(checks - checks_failed) + " of " + std::to_string(checks) + " pass" : "")
             << "</td><td>" << html_escape(worst_of(*o)) << "</td></tr>\n";
    }
    html << "</table>\n";

    for (const Outcome* o : order) {
        const Case& k = *o->spec;
        const std::string n = html_escape(k.name), u = url_escape(k.name);
        html << "<section class=\"case " << (o->pass ? "pass" : "fail") << "\" id=\"case-" << u << "\"><h2><span class="
             << (o->pass ? "pass>PASS" : "fail>FAIL") << "</span> " << n << " <small>" << html_escape(describe(k))
             << "</small></h2>\n<div class=row>";
        const auto figure = [&](const raster::Image& image, const std::string& suffix, const std::string& caption) {
            if (image.empty()) {
                html << "<figure><figcaption>" << caption << "</figcaption></figure>";
                return;
            }
            const std::string file = u + "." + suffix + ".png";
            html << "<figure><a href=\"" << file << "\"><img src=\"" << file << "\" alt=\"" << n << " " << suffix
                 << "\"></a><figcaption>" << caption << "</figcaption></figure>";
        };
        figure(o->golden, "golden", o->has_golden ? "golden" : "no golden");
        figure(o->actual, "actual", "actual");
        figure(o->diff, "diff", o->has_golden ? "diff: " + diff_legend(k.thresholds) : "no diff");
        html << "<div class=facts><table><tr><th></th><th>measured</th><th>limit</th></tr>\n";
        for (const auto& m : o->measures)
            html << "<tr class=" << (m.pass() ? "pass" : "fail") << "><td>" << html_escape(m.source + ": " + m.what)
                 << "</td><td class=num>" << measured(m) << "</td><td>" << limit_text(m) << "</td></tr>\n";
        html << "</table>";
        if (o->has_golden)
            html << "<p class=info>thresholds: fail " << number(k.thresholds.fail) << " per channel, at most "
                 << number(k.thresholds.fail_percent) << "% of the pixels above it, none above "
                 << number(k.thresholds.hard_fail) << ". Mean error " << number(o->comparison.mean_error) << ", PSNR "
                 << number(o->comparison.psnr) << " dB, " << o->comparison.failing_pixels << " of "
                 << o->comparison.pixels << " pixels failing; the largest error at (" << o->comparison.max_x << ", "
                 << o->comparison.max_y << ").</p>";
        if (o->updated) html << "<p class=info>golden written by --update</p>";
        if (!o->problems.empty()) {
            html << "<ul>";
            for (const auto& p : o->problems) html << "<li>" << html_escape(p) << "</li>";
            html << "</ul>";
        }
        html << "</div></div></section>\n";
    }

    for (const auto& o : outcomes) {
        if (!o.actual.empty()) folder.write_image(o.spec->name + ".actual.png", o.actual);
        if (!o.golden.empty()) folder.write_image(o.spec->name + ".golden.png", o.golden);
        if (!o.diff.empty()) folder.write_image(o.spec->name + ".diff.png", o.diff);
    }
    folder.write_text("index.html", html.str());
    folder.commit();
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
    // Opened before any frame is drawn, so a folder that takes no files fails at once; the files
    // are written only once every case has run.
    std::optional<samples::OutputFolder> report;
    if (report_text) report.emplace(fs::path(*report_text), "--report");

    const engine::ShaderLibrary shaders(shader_folder ? fs::path(*shader_folder) : fs::path());
    std::map<engine::Api, std::unique_ptr<engine::Context>> contexts;
    std::vector<Outcome> outcomes;
    std::vector<std::pair<fs::path, raster::Image>> pending;  // goldens --update writes at the end
    outcomes.reserve(cases.size());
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
        o.spec = &k;
        std::optional<Scene> built;  // a model that cannot load says which case it is
        try {
            built.emplace(*context, shaders, k.scene);
        } catch (const Error& e) {
            throw Error("case '" + k.name + "': " + e.what());
        }
        Scene& scene = *built;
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

        bool checks_pass = o.problems.empty();
        for (const auto& m : o.measures) checks_pass = checks_pass && m.pass();
        const fs::path golden = golden_folder / k.golden;
        // Written after the last case, so a case that cannot run leaves every golden as it was.
        if (update && checks_pass) {
            pending.push_back({golden, frame});
            o.updated = true;
        }
        if (o.updated || fs::exists(golden)) {
            raster::Image expected = o.updated ? frame : engine::load_image(golden);
            if (expected.width != frame.width || expected.height != frame.height) {
                o.problems.push_back("golden " + golden.string() + " is " + std::to_string(expected.width) + "x" +
                                     std::to_string(expected.height) + ", the frame " + std::to_string(frame.width) +
                                     "x" + std::to_string(frame.height));
            } else {
                o.has_golden = true;
                o.comparison = tooling::compare_images(frame, expected, k.thresholds);
                o.measures.insert(o.measures.begin(),
                                  {{"golden", "pixels above " + number(k.thresholds.fail),
                                    tooling::failing_percent(o.comparison), k.thresholds.fail_percent, true, "%"},
                                   {"golden", "largest error", o.comparison.max_error, k.thresholds.hard_fail, true, ""}});
                if (report) o.diff = tooling::difference_image(frame, expected, k.thresholds);
            }
            if (report) o.golden = std::move(expected);
        } else {
            o.problems.push_back("no golden " + golden.string() + " (--update writes it)");
        }
        o.pass = o.problems.empty();
        for (const auto& m : o.measures) o.pass = o.pass && m.pass();
        std::printf("%s %s", o.pass ? "PASS" : "FAIL", k.name.c_str());
        if (o.has_golden)
            std::printf("  max %.4f  mean %.5f  PSNR %.1f dB  failing %zu/%zu", o.comparison.max_error,
                        o.comparison.mean_error, o.comparison.psnr, o.comparison.failing_pixels, o.comparison.pixels);
        if (o.updated) std::printf("  (golden written)");
        std::printf("\n");
        for (const auto& m : o.measures)
            if (!m.pass())
                std::printf("     %s: %s = %s (%s)\n", m.source.c_str(), m.what.c_str(), measured(m).c_str(),
                            limit_text(m).c_str());
        for (const auto& p : o.problems) std::printf("     %s\n", p.c_str());
        if (report) o.actual = frame;
        outcomes.push_back(std::move(o));
        progress.step(int(outcomes.size()));
    }
    for (const auto& [path, frame] : pending) engine::save_image(frame, path);
    if (report) write_report(*report, *spec_text, golden_folder, outcomes);
    int failed = 0;
    for (const auto& o : outcomes) failed += !o.pass;
    std::printf("%s\n", summary_line(outcomes).c_str());
    return failed ? 1 : 0;
}

}  // namespace sinew::viewer
