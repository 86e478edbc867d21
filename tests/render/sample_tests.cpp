// Every course sample, headless on both APIs: exit code, frames against goldens, and one
// semantic check each, so a wrong golden cannot pass.
#include "process.hpp"

#include <sinew/engine/image.hpp>
#include <sinew/tooling/image_compare.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>

namespace {

using sinew::raster::Image;
namespace fs = std::filesystem;

constexpr int width = 256, height = 192;

struct Rgb {
    double r, g, b;
};

Rgb at(const Image& image, int x, int y) {
    const auto* p = image.pixel(x, y);
    return {p[0] / 255.0, p[1] / 255.0, p[2] / 255.0};
}

void expect_color(const Image& image, int x, int y, Rgb expected, double tolerance) {
    const Rgb c = at(image, x, y);
    EXPECT_NEAR(c.r, expected.r, tolerance) << "red at (" << x << ", " << y << ")";
    EXPECT_NEAR(c.g, expected.g, tolerance) << "green at (" << x << ", " << y << ")";
    EXPECT_NEAR(c.b, expected.b, tolerance) << "blue at (" << x << ", " << y << ")";
}

bool is_background(Rgb c) { return c.r < 0.15 && c.g < 0.15 && c.b < 0.17; }

// llvmpipe renders the same frame bit for bit on one machine; another CPU or Mesa build may
// round a few edge pixels differently. A channel off by more than 4/255 fails a pixel, and up
// to 0.5% of the pixels may fail (antialiased-looking edges of thin features), never one by
// more than 64/255 (a moved or missing object).
constexpr sinew::tooling::CompareThresholds sample_thresholds{4.0 / 255.0, 0.5, 64.0 / 255.0};

void compare_with_golden(const Image& actual, const std::string& golden_name,
                         const sinew::tooling::CompareThresholds& t = sample_thresholds) {
    const fs::path golden = fs::path(SINEW_SOURCE_DIR) / "tests/golden" / (golden_name + ".png");
    const fs::path out = fs::path(SINEW_TEST_OUT) / "golden";
    fs::create_directories(out);
    if (const char* update = std::getenv("SINEW_UPDATE_GOLDEN"); update && std::string(update) == "1") {
        // A frame that failed its semantic checks never becomes a golden.
        ASSERT_FALSE(::testing::Test::HasFailure()) << "not writing golden " << golden;
        sinew::engine::save_image(actual, golden);
        GTEST_SKIP() << "wrote golden " << golden;
    }
    ASSERT_TRUE(fs::exists(golden)) << "no golden " << golden << " (SINEW_UPDATE_GOLDEN=1 makes it)";
    const Image expected = sinew::engine::load_image(golden);
    const auto c = sinew::tooling::compare_images(actual, expected, t);
    const double percent = sinew::tooling::failing_percent(c);
    if (!sinew::tooling::passes(c, t)) {
        sinew::engine::save_image(actual, out / (golden_name + ".actual.png"));
        sinew::engine::save_image(sinew::tooling::difference_image(actual, expected, t), out / (golden_name + ".diff.png"));
        ADD_FAILURE() << golden_name << ": " << c.failing_pixels << " pixels (" << percent << "%) above " << t.fail
                      << ", max error " << c.max_error << " at (" << c.max_x << ", " << c.max_y
                      << "); actual and diff written to " << out;
    }
}

using Check = std::function<void(const Image& first, const Image& second)>;

const std::map<std::string, Check>& semantic_checks() {
    static const std::map<std::string, Check> checks = {
        {"01_triangle",
         [](const Image& f, const Image&) {
             // The pixel's color is its barycentric mix of red, green and blue vertices.
             const int x = width / 2, y = height / 2;
             const double px = (x + 0.5) / width * 2 - 1, py = 1 - (y + 0.5) / height * 2;
             const double ax = -0.9, ay = -0.5, bx = 0.9, by = -0.5, cx = 0.0, cy = 1.0;
             const double area = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
             const double wa = ((bx - px) * (cy - py) - (cx - px) * (by - py)) / area;
             const double wb = ((cx - px) * (ay - py) - (ax - px) * (cy - py)) / area;
             const double wc = 1 - wa - wb;
             expect_color(f, x, y, {wa, wb, wc}, 2.0 / 255);
             EXPECT_TRUE(is_background(at(f, 2, 2)));
         }},
        {"02_cube",
         [](const Image& f, const Image& s) {
             EXPECT_FALSE(is_background(at(f, width / 2, height / 2))) << "the cube covers the centre";
             EXPECT_TRUE(is_background(at(f, 2, 2)));
             EXPECT_NE(f.rgba, s.rgba) << "the cube spins between frames";
         }},
        {"03_textured_cube",
         [](const Image& f, const Image& s) {
             const Rgb c = at(f, width / 2, height / 2);
             EXPECT_FALSE(is_background(c));
             EXPECT_GT(c.r, c.b) << "the crate texture is brown-orange";
             EXPECT_NE(f.rgba, s.rgba);
         }},
        {"04_shader_animation",
         [](const Image& f, const Image& s) {
             // Culling is off, so without holes the depth test would hide every far face. The
             // far faces (seen from inside, tinted blue) show only through the discarded texels.
             int far_faces = 0, near_faces = 0;
             for (int y = 0; y < height; ++y)
                 for (int x = 0; x < width; ++x) {
                     const Rgb c = at(f, x, y);
                     if (is_background(c)) continue;
                     far_faces += c.b > c.r + 0.05;
                     near_faces += c.r > c.b + 0.05;
                 }
             EXPECT_GT(far_faces, near_faces / 20) << "the far faces show through the holes";
             EXPECT_GT(near_faces, far_faces) << "most of what shows is the near faces";
             EXPECT_NE(f.rgba, s.rgba) << "the texture scrolls with uTime";
         }},
        {"05_solar_system",
         [](const Image& f, const Image& s) {
             // The sun at the origin is the centre of the view; it is emissive only.
             expect_color(f, width / 2, height / 2, {1.0, 0.85, 0.3}, 2.0 / 255);
             EXPECT_NE(f.rgba, s.rgba) << "planets move";
         }},
        {"06_depth_and_blending",
         [](const Image& f, const Image&) {
             const int w = width / 2, h = height / 2;
             // Bottom right: green at alpha 0.5 over yellow gives (0.5, 1, 0).
             expect_color(f, w + w / 2, h + h / 2, {0.5, 1.0, 0.0}, 1.0 / 255);
             // Bottom left, right half: with glPolygonOffset no pixel of the red back quad shows.
             int red = 0, green = 0;
             for (int y = h; y < height; ++y)
                 for (int x = w / 2; x < w; ++x) {
                     const Rgb c = at(f, x, y);
                     red += c.r > 0.5 && c.g < 0.5;
                     green += c.g > 0.5 && c.r < 0.5;
                 }
             EXPECT_EQ(red, 0) << "z-fight fixed: the back quad is hidden";
             EXPECT_GT(green, (w / 2) * h / 4) << "the front quad is drawn";
             // Top row: where the quads overlap, without depth test the far (blue) one was
             // drawn last; with it the near (red) one wins.
             const int ox = w / 2 - w / 20, oy = h / 2 - h / 12;
             const Rgb painter = at(f, ox, oy), depth = at(f, w + ox, oy);
             EXPECT_GT(painter.b, painter.r);
             EXPECT_GT(depth.r, depth.b);
         }},
        {"07_lighting",
         [](const Image& f, const Image&) {
             double lambert_max = 0, phong_max = 0;
             for (int y = 0; y < height; ++y)
                 for (int x = 0; x < width; ++x) {
                     const Rgb c = at(f, x, y);
                     const double v = c.r + c.g + c.b;
                     (x < width / 2 ? lambert_max : phong_max) = std::max(x < width / 2 ? lambert_max : phong_max, v);
                 }
             // A white specular highlight only on the Phong sphere.
             EXPECT_GT(phong_max, lambert_max + 0.3);
             EXPECT_GT(lambert_max, 0.8) << "the Lambert sphere is lit";
         }},
    };
    return checks;
}

struct Case {
    std::string sample;
    std::string api;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.sample << " on " << c.api; }

class SampleTest : public ::testing::TestWithParam<Case> {};

TEST_P(SampleTest, RendersGoldenAndSemanticFrames) {
    const auto& [sample, api] = GetParam();
    const fs::path out = fs::path(SINEW_TEST_OUT) / "samples" / (sample + "_" + api);
    fs::remove_all(out);
    const auto run = sinew::test::run_program(
        sinew::test::bin(sample), {"--headless", "--frames", "2", "--size", std::to_string(width) + "x" + std::to_string(height),
                                   "--api", api, "--time", "0.5", "--fps", "4", "--out", out.string()});
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_EQ(run.output.find("gl error"), std::string::npos) << run.output;
    const Image first = sinew::engine::load_image(out / (sample + "_0000.png"));
    const Image second = sinew::engine::load_image(out / (sample + "_0001.png"));
    ASSERT_EQ(first.width, width);
    ASSERT_EQ(first.height, height);
    semantic_checks().at(sample)(first, second);
    // Every frame rendered is compared: frame 0 with NAME_API.png, frame k with NAME_API_framek.png.
    std::size_t written = 0;
    for (const auto& entry : fs::directory_iterator(out)) written += entry.path().extension() == ".png";
    EXPECT_EQ(written, 2u) << "frames written that no golden checks";
    compare_with_golden(first, sample + "_" + api);
    compare_with_golden(second, sample + "_" + api + "_frame1");
}

std::vector<Case> all_cases() {
    std::vector<Case> cases;
    for (const auto& [sample, check] : semantic_checks())
        for (const char* api : {"gl33", "gles30"}) cases.push_back({sample, api});
    return cases;
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleTest, ::testing::ValuesIn(all_cases()),
                         [](const auto& info) { return info.param.sample + "_" + info.param.api; });

}  // namespace
