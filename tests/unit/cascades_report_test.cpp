// `sinew cascades`: the JSON parses and says what compute_cascades says, both from the function
// and from the command itself; the diagram draws the cascades in their colours.
#include <sinew/shadows/cascade_colors.hpp>
#include <sinew/shadows/cascade_report.hpp>
#include <sinew/shadows/cascades.hpp>

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace {

using namespace sinew::shadows;

// A minimal JSON reader: objects, arrays, numbers, strings; enough to check the command's output.
struct Json {
    std::variant<double, std::string, std::vector<Json>, std::map<std::string, Json>> value;
    const Json& operator[](const std::string& key) const { return std::get<3>(value).at(key); }
    const Json& operator[](std::size_t i) const { return std::get<2>(value).at(i); }
    std::size_t size() const { return value.index() == 2 ? std::get<2>(value).size() : std::get<3>(value).size(); }
    double number() const { return std::get<0>(value); }
};

class Reader {
public:
    explicit Reader(std::string text) : text_(std::move(text)) {}
    Json document() {
        Json j = parse();
        skip();
        if (pos_ != text_.size()) throw std::runtime_error("trailing text at " + std::to_string(pos_));
        return j;
    }

private:
    void skip() {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }
    void expect(char c) {
        skip();
        if (pos_ >= text_.size() || text_[pos_] != c) throw std::runtime_error(std::string("expected ") + c);
        ++pos_;
    }
    bool peek(char c) {
        skip();
        return pos_ < text_.size() && text_[pos_] == c;
    }
    std::string string() {
        expect('"');
        const std::size_t end = text_.find('"', pos_);
        if (end == std::string::npos) throw std::runtime_error("unterminated string");
        std::string s = text_.substr(pos_, end - pos_);
        pos_ = end + 1;
        return s;
    }
    Json parse() {
        skip();
        Json j;
        if (peek('{')) {
            expect('{');
            std::map<std::string, Json> object;
            if (!peek('}')) do {
                    std::string key = string();
                    expect(':');
                    if (!object.emplace(key, parse()).second) throw std::runtime_error("duplicate key " + key);
                } while (peek(',') && (expect(','), true));
            expect('}');
            j.value = std::move(object);
        } else if (peek('[')) {
            expect('[');
            std::vector<Json> array;
            if (!peek(']')) do
                    array.push_back(parse());
                while (peek(',') && (expect(','), true));
            expect(']');
            j.value = std::move(array);
        } else if (peek('"')) {
            j.value = string();
        } else {
            std::size_t used = 0;
            j.value = std::stod(text_.substr(pos_), &used);
            pos_ += used;
        }
        return j;
    }
    std::string text_;
    std::size_t pos_ = 0;
};

void expect_matches(const Json& json, const CascadeSet& set) {
    ASSERT_EQ(json.size(), 2u) << "exactly splits and cascades";
    ASSERT_EQ(json["splits"].size(), std::size_t(set.count) + 1);
    for (int i = 0; i <= set.count; ++i)
        EXPECT_NEAR(json["splits"][std::size_t(i)].number(), set.splits[std::size_t(i)], 1e-6 * set.splits[std::size_t(i)]);
    ASSERT_EQ(json["cascades"].size(), std::size_t(set.count));
    for (int i = 0; i < set.count; ++i) {
        const Json& c = json["cascades"][std::size_t(i)];
        const Cascade& expected = set.cascades[std::size_t(i)];
        ASSERT_EQ(c.size(), 4u);
        EXPECT_NEAR(c["near"].number(), expected.near, 1e-6 * expected.near);
        EXPECT_NEAR(c["far"].number(), expected.far, 1e-6 * expected.far);
        EXPECT_NEAR(c["texel_world_size"].number(), expected.texel_world_size, 1e-6 * expected.texel_world_size);
        ASSERT_EQ(c["light_view_proj"].size(), 16u);
        for (int k = 0; k < 16; ++k)  // column-major: element k is column k / 4, row k % 4
            EXPECT_NEAR(c["light_view_proj"][std::size_t(k)].number(), expected.light_view_proj[k / 4][k % 4],
                        1e-6 + 1e-6 * std::abs(expected.light_view_proj[k / 4][k % 4]));
    }
}

CascadeSet command_cascades(float near_plane, float far_plane, int count, float lambda) {
    CascadeCamera camera;  // the command's: at the origin looking down -Z
    camera.near_plane = near_plane;
    camera.far_plane = far_plane;
    camera.fov_y_degrees = 60;
    camera.aspect = 1.7777778f;
    CascadeSettings s;
    s.count = count;
    s.lambda = lambda;
    s.resolution = 2048;
    return compute_cascades(s, camera, {-0.4f, -1.0f, -0.3f});
}

TEST(CascadeReport, JsonParsesAndMatchesTheMath) {
    const CascadeSet set = command_cascades(1, 1000, 3, 1);
    const Json json = Reader(cascades_json(set)).document();
    expect_matches(json, set);
    EXPECT_NEAR(json["splits"][1].number(), 10.0, 1e-4);
}

#ifdef SINEW_COMMAND
std::string run(const std::string& command, int& status) {
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    std::string out;
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe.get())) > 0) out.append(buffer, n);
    status = pclose(pipe.release());
    return out;
}

// The build that has these tests has the command (tests/CMakeLists.txt): a missing binary fails.
std::filesystem::path sinew_binary() { return SINEW_COMMAND; }

TEST(CascadeReport, CommandJsonMatchesTheMath) {
    const auto binary = sinew_binary();
    ASSERT_TRUE(std::filesystem::exists(binary)) << "no " << binary;
    int status = 0;
    const std::string out =
        run(binary.string() + " cascades --near 0.5 --far 250 --count 4 --lambda 0.8 --json", status);
    ASSERT_EQ(status, 0) << out;
    expect_matches(Reader(out).document(), command_cascades(0.5f, 250, 4, 0.8f));
}

TEST(CascadeReport, CommandRejectsBadInputWithOneLine) {
    const auto binary = sinew_binary();
    ASSERT_TRUE(std::filesystem::exists(binary)) << "no " << binary;
    for (const char* args : {"--near 0", "--near 5 --far 2", "--count 0", "--count 9", "--lambda 1.5",
                             "--resolution 8", "--light-dir 0,0,0", "--fov 190", "--near x"}) {
        int status = 0;
        const std::string err = run(binary.string() + " cascades " + args + " 2>&1 >/dev/null", status);
        EXPECT_NE(status, 0) << args;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
        EXPECT_EQ(err.rfind("sinew cascades: ", 0), 0u) << err;
    }
}
#endif  // SINEW_COMMAND

TEST(CascadeReport, DiagramDrawsEveryCascadeInItsColour) {
    const CascadeSet set = command_cascades(0.5f, 60, 4, 0.7f);
    CascadeCamera camera;
    camera.near_plane = 0.5f;
    camera.far_plane = 60;
    camera.aspect = 1.7777778f;
    const sinew::raster::Image image = cascade_diagram(set, camera, 400, 400);
    for (int i = 0; i < set.count; ++i) {
        int found = 0;
        // The light boxes are drawn at 3/4 of the cascade colour (split planes at full colour).
        const glm::vec3 c = glm::round(glm::clamp(cascade_colors[std::size_t(i)] * 0.75f, 0.0f, 1.0f) * 255.0f) / 255.0f;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const auto* p = image.pixel(x, y);
                if (std::abs(p[0] - c.r * 255) < 2 && std::abs(p[1] - c.g * 255) < 2 && std::abs(p[2] - c.b * 255) < 2)
                    ++found;
            }
        EXPECT_GT(found, 10) << "cascade " << i << "'s light box";
    }
    // The camera (at the origin, looking down -Z) sits below the middle: far is up the image.
    const auto* eye_row = image.pixel(image.width / 2, image.height - 1);
    EXPECT_EQ(eye_row[0], 24);
}

}  // namespace

namespace {

// ---- The split report --------------------------------------------------------------------

CascadeReportInput report_input(float near_plane, float far_plane, int count, float lambda) {
    CascadeReportInput in;
    in.camera.near_plane = near_plane;
    in.camera.far_plane = far_plane;
    in.camera.aspect = 1.7777778f;
    in.settings.count = count;
    in.settings.lambda = lambda;
    in.light_direction = {-0.4f, -1.0f, -0.3f};
    return in;
}

int pixels_of(const sinew::raster::Image& image, glm::vec3 color) {
    const glm::vec3 c = glm::round(glm::clamp(color, 0.0f, 1.0f) * 255.0f);
    int found = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const auto* p = image.pixel(x, y);
            found += std::abs(p[0] - c.r) < 2 && std::abs(p[1] - c.g) < 2 && std::abs(p[2] - c.b) < 2;
        }
    return found;
}

TEST(CascadeSplitReport, CurvesFollowTheCascades) {
    const CascadeReportInput in = report_input(0.1f, 1000.0f, 4, 0.9f);
    const CascadeReport report = cascade_report(in);
    ASSERT_EQ(report.set.count, 4);
    ASSERT_EQ(report.curves.size(), 3u) << "chosen, lambda 0, lambda 1 (no bounds: no depth-fitted curve)";
    EXPECT_NEAR(report.curves[1].set.splits[1], 0.1f + (1000.0f - 0.1f) / 4, 1e-2f) << "lambda 0 is uniform";
    EXPECT_NEAR(report.curves[2].set.splits[1], 0.1f * std::pow(10000.0f, 0.25f), 1e-3f) << "lambda 1 is logarithmic";
    for (int i = 0; i < 4; ++i) {
        const Cascade& c = report.set.cascades[std::size_t(i)];
        const float mid = 0.5f * (c.near + c.far);
        EXPECT_FLOAT_EQ(texel_size_at(report.set, mid), c.texel_world_size) << i;
        // Within a cascade the texels stay, the pixels grow with distance: the ratio rises.
        EXPECT_LT(texels_per_pixel_at(report.set, in.camera, 720, c.near + 0.01f * (c.far - c.near)),
                  texels_per_pixel_at(report.set, in.camera, 720, c.far - 0.01f * (c.far - c.near)));
    }
    const float d = 10.0f, pixel = 2.0f * d * std::tan(glm::radians(30.0f)) / 720.0f;
    EXPECT_NEAR(texels_per_pixel_at(report.set, in.camera, 720, d), pixel / texel_size_at(report.set, d), 1e-6f);
    EXPECT_EQ(texel_size_at(report.set, 0.05f), 0.0f) << "before the near plane: no cascade";
    EXPECT_EQ(texel_size_at(report.set, 2000.0f), 0.0f);
    EXPECT_EQ(report.json, cascades_json(report.set));
}

TEST(CascadeSplitReport, PicturesAndPageHoldWhatTheySay) {
    CascadeReportInput in = report_input(0.5f, 60.0f, 4, 0.75f);
    in.scene_bounds = {{-10.0f, 0.0f, -70.0f}, {10.0f, 4.0f, 2.0f}};
    const CascadeReport report = cascade_report(in);
    ASSERT_EQ(report.curves.size(), 4u) << "with bounds, the depth-fitted curve too";
    for (const auto* image : {&report.top_view, &report.side_view, &report.texel_plot, &report.aliasing_plot,
                              &report.top_view_near, &report.side_view_near})
        EXPECT_FALSE(image->empty());
    // Each cascade's colour in the top view (split plane, label, legend swatch) and the plot.
    for (int i = 0; i < 4; ++i) {
        EXPECT_GT(pixels_of(report.top_view, cascade_colors[std::size_t(i)]), 200) << i;
        EXPECT_GT(pixels_of(report.texel_plot, cascade_colors[std::size_t(i)]), 20) << i;
    }
    // The page names every picture and the JSON, and lists each cascade's numbers.
    for (const char* name : {report_top_view, report_side_view, report_texel_plot, report_aliasing_plot,
                             report_top_view_near, report_side_view_near, report_json})
        EXPECT_NE(report.html.find(std::string("\"") + name + "\""), std::string::npos) << name;
    for (int i = 0; i < 4; ++i) EXPECT_NE(report.html.find("C" + std::to_string(i) + "</td>"), std::string::npos);
    EXPECT_NE(report.html.find("Depth-fitted"), std::string::npos);
    // Invalid input: an empty report.
    in.settings.count = 0;
    EXPECT_EQ(cascade_report(in).set.count, 0);
    EXPECT_TRUE(cascade_report(in).html.empty());
}

// ---- Depth-fitted splits -----------------------------------------------------------------

TEST(CascadeDepthFit, SplitsCoverWhatTheBoundsHoldInView) {
    CascadeCamera camera;  // at the origin looking down -Z
    camera.near_plane = 0.1f;
    camera.far_plane = 500.0f;
    camera.aspect = 1.5f;
    // A box from 3 to 40 in front of the camera, wider than the view.
    const Aabb box{{-100.0f, -100.0f, -40.0f}, {100.0f, 100.0f, -3.0f}};
    float lo = 0, hi = 0;
    ASSERT_TRUE(view_depth_range(camera, box, lo, hi));
    EXPECT_NEAR(lo, 3.0f, 0.05f) << "within the rounding slack (1e-4 of the box)";
    EXPECT_NEAR(hi, 40.0f, 0.05f);
    // Cut by the frustum: a box off to the side reaches only as deep as the view holds it.
    const Aabb side{{20.0f, -1.0f, -100.0f}, {30.0f, 1.0f, -1.0f}};
    ASSERT_TRUE(view_depth_range(camera, side, lo, hi));
    const float tan_x = std::tan(glm::radians(30.0f)) * 1.5f;
    EXPECT_NEAR(lo, 20.0f / tan_x, 0.05f) << "the first depth where the view's edge reaches x = 20";
    EXPECT_NEAR(hi, 100.0f, 0.05f);
    EXPECT_FALSE(view_depth_range(camera, Aabb{{-1, -1, 1}, {1, 1, 5}}, lo, hi)) << "behind the camera";
    EXPECT_FALSE(view_depth_range(camera, Aabb{}, lo, hi));

    CascadeSettings s;
    s.count = 4;
    s.lambda = 0.75f;
    s.depth_fit = true;
    const CascadeSet fitted = compute_cascades(s, camera, {0, -1, 0}, box);
    ASSERT_EQ(fitted.count, 4);
    // Out to the eighth-octave grid: at most 2^(1/8) past the range each way, never inside it.
    const float octave8 = std::exp2(0.125f);
    EXPECT_LE(fitted.splits[0], 3.0f);
    EXPECT_GE(fitted.splits[0], 3.0f / octave8 - 0.05f);
    EXPECT_GE(fitted.splits[4], 40.0f);
    EXPECT_LE(fitted.splits[4], 40.0f * octave8 + 0.05f);
    s.depth_fit = false;
    const CascadeSet plain = compute_cascades(s, camera, {0, -1, 0}, box);
    // The same texels over a twelfth of the range: every cascade sharper.
    for (int i = 0; i < 4; ++i)
        EXPECT_LT(fitted.cascades[std::size_t(i)].texel_world_size, plain.cascades[std::size_t(i)].texel_world_size) << i;
    // Without bounds there is nothing to fit to: no cascades.
    s.depth_fit = true;
    EXPECT_EQ(compute_cascades(s, camera, {0, -1, 0}, Aabb{}).count, 0);
    // Bounds that miss the view: the camera's own range.
    const CascadeSet missed = compute_cascades(s, camera, {0, -1, 0}, Aabb{{-1, -1, 1}, {1, 1, 5}});
    ASSERT_EQ(missed.count, 4);
    EXPECT_FLOAT_EQ(missed.splits[0], 0.1f);
    EXPECT_FLOAT_EQ(missed.splits[4], 500.0f);
}

}  // namespace

#ifdef SINEW_COMMAND
namespace {

TEST(CascadeSplitReport, CommandWritesTheFolder) {
    const auto binary = sinew_binary();
    ASSERT_TRUE(std::filesystem::exists(binary)) << "no " << binary;
    const std::filesystem::path dir = std::filesystem::path(SINEW_TEST_OUT) / "cascades_report";
    std::filesystem::remove_all(dir);
    int status = 0;
    const std::string out = run(binary.string() + " cascades --near 0.1 --far 1000 --count 4 --lambda 0.9 --bounds "
                                                  "-50,-10,-900,50,10,-5 --depth-fit --report " + dir.string(), status);
    ASSERT_EQ(status, 0) << out;
    for (const char* name : {report_page, report_top_view, report_side_view, report_texel_plot, report_aliasing_plot,
                             report_top_view_near, report_side_view_near, report_json})
        EXPECT_GT(std::filesystem::file_size(dir / name), 100u) << name;
    // The JSON beside the page is the cascades the command printed.
    std::FILE* f = std::fopen((dir / report_json).c_str(), "rb");
    ASSERT_NE(f, nullptr);
    std::string json(std::size_t(std::filesystem::file_size(dir / report_json)), '\0');
    EXPECT_EQ(std::fread(json.data(), 1, json.size(), f), json.size());
    std::fclose(f);
    const Json parsed = Reader(json).document();
    // Depth-fitted: the bounds run 5 .. 900 in front of the camera (out to eighth octaves).
    EXPECT_GT(parsed["splits"][0].number(), 4.5);
    EXPECT_LE(parsed["splits"][0].number(), 5.0);
    EXPECT_GE(parsed["splits"][4].number(), 899.9);
    EXPECT_LT(parsed["splits"][4].number(), 990.0);
}

TEST(CascadeSplitReport, CommandRejectsBadInputAndWritesNothing) {
    const auto binary = sinew_binary();
    ASSERT_TRUE(std::filesystem::exists(binary)) << "no " << binary;
    const std::filesystem::path base = std::filesystem::path(SINEW_TEST_OUT) / "cascades_report_bad";
    std::filesystem::remove_all(base);
    std::filesystem::create_directories(base);
    { std::FILE* f = std::fopen((base / "file").c_str(), "wb"); ASSERT_NE(f, nullptr); std::fclose(f); }
    const std::string under_file = (base / "file" / "report").string();
    // Each launch costs a process start: the cases that matter, a few flags at once.
    for (const std::string& args : {"--report " + under_file, "--report " + (base / "file").string(),
                                   std::string("--depth-fit --report x"), std::string("--bounds 0,0,0,-1,1,1 --report x"),
                                   std::string("--splits 1,2,3,4,5 --depth-fit --bounds 0,0,0,1,1,1")}) {
        int status = 0;
        const std::string err = run(binary.string() + " cascades " + args + " 2>&1 >/dev/null", status);
        EXPECT_NE(status, 0) << args;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
        EXPECT_EQ(err.rfind("sinew cascades: ", 0), 0u) << err;
    }
    // Nothing was made: the folder holds the one file it had.
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(base), std::filesystem::directory_iterator{}), 1);
    EXPECT_FALSE(std::filesystem::exists("x"));
}

}  // namespace
#endif  // SINEW_COMMAND
