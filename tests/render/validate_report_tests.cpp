// What `sinew validate --report` tells a person: the summary line with its numbers, failures
// before passes, each failing case's measured values against its limits, and a diff image that
// shows every differing pixel (on a scale the page states).
#include "process.hpp"

#include <sinew/engine/image.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using sinew::test::bin;
using sinew::test::run_program;
using sinew::test::search;

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string last_line(const std::string& text) {
    const auto end = text.find_last_not_of('\n');
    const auto start = text.rfind('\n', end);
    return text.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

bool grey(const std::uint8_t* p) { return p[0] == p[1] && p[1] == p[2]; }

// Checks that NAME.diff.png is grey exactly where NAME.actual.png equals NAME.golden.png and
// returns how many of its pixels wear the failing colours.
long failing_colours(const fs::path& report, const std::string& name) {
    const auto actual = sinew::engine::load_image(report / (name + ".actual.png"));
    const auto golden = sinew::engine::load_image(report / (name + ".golden.png"));
    const auto diff = sinew::engine::load_image(report / (name + ".diff.png"));
    EXPECT_EQ(diff.width, actual.width);
    EXPECT_EQ(diff.height, actual.height);
    if (diff.width != actual.width || diff.height != actual.height) return -1;
    long wrongly_coloured = 0, failing = 0;
    for (int y = 0; y < diff.height; ++y) {
        for (int x = 0; x < diff.width; ++x) {
            const std::uint8_t *a = actual.pixel(x, y), *g = golden.pixel(x, y), *d = diff.pixel(x, y);
            wrongly_coloured += std::equal(a, a + 4, g) != grey(d);
            failing += (d[0] >= 230 && d[2] == 0) || (d[0] == 255 && d[1] == 0 && d[2] == 255);
        }
    }
    EXPECT_EQ(wrongly_coloured, 0) << name << ": the diff is grey where the frames differ or coloured where not";
    return failing;
}

TEST(ValidateReport, SummaryFailuresFirstMeasuredValuesAndAVisibleDiff) {
    const fs::path folder = fs::path(SINEW_TEST_OUT) / "validate_report";
    fs::remove_all(folder);
    fs::create_directories(folder);
    // "same" matches its golden; "wrong", listed after it, is the walk against the wave's golden.
    std::ofstream(folder / "spec.json") << R"({"cases": [
        {"name": "same", "demo": true, "clip": "walk", "time": 0.25, "size": [320, 240], "golden": "demo_walk_gl33.png",
         "checks": ["covers_pose", "ground_lit"]},
        {"name": "wrong", "demo": true, "clip": "walk", "time": 0.25, "size": [320, 240],
         "golden": "demo_wave_skeleton_gl33.png", "checks": ["ground_lit"]}]})";
    const fs::path goldens = fs::path(SINEW_SOURCE_DIR) / "tests/golden/validate";
    const auto r = run_program(bin("sinew"), {"validate", (folder / "spec.json").string(), "--golden", goldens.string(),
                                              "--report", (folder / "report").string()});
    ASSERT_EQ(r.exit_code, 1) << r.output;

    std::vector<std::string> m;
    ASSERT_TRUE(search(r.output, R"(FAIL wrong  max ([0-9.]+) .* failing ([0-9]+)/([0-9]+))", &m)) << r.output;
    const double max_error = std::stod(m[1]);
    const long failing = std::stol(m[2]), pixels = std::stol(m[3]);
    EXPECT_GT(failing, pixels / 100) << "the walk and the wave differ in more than 1% of the pixels";

    // The summary: counts, and the worst case's measure against its limit, with its own numbers.
    const std::string summary = last_line(r.output);
    ASSERT_TRUE(search(summary, R"(^1 passed, 1 failed; worst: wrong: golden: pixels above 0\.01569 = ([0-9.]+)% \(at most 0\.5%\)$)", &m))
        << summary;
    EXPECT_NEAR(std::stod(m[1]), 100.0 * double(failing) / double(pixels), 0.001);

    const std::string html = read_text(folder / "report/index.html");
    EXPECT_NE(html.find(summary), std::string::npos) << "the page opens with the same summary";
    EXPECT_LT(html.find("1 passed, 1 failed"), html.find("<table")) << "the summary comes before anything else";
    const auto wrong_at = html.find("id=\"case-wrong\""), same_at = html.find("id=\"case-same\"");
    ASSERT_NE(wrong_at, std::string::npos);
    ASSERT_NE(same_at, std::string::npos);
    EXPECT_LT(wrong_at, same_at) << "the failure comes first although the spec lists it second";
    // The failing case's section holds its measured values and its limits.
    const std::string wrong = html.substr(wrong_at, same_at - wrong_at);
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", max_error);
    EXPECT_NE(wrong.find(std::string(">") + text + "<"), std::string::npos) << "largest error " << text;
    EXPECT_NE(wrong.find("at most 0.25"), std::string::npos);
    EXPECT_NE(wrong.find("at most 0.5%"), std::string::npos);
    EXPECT_NE(wrong.find("ground_lit: luminance of the ground"), std::string::npos);
    EXPECT_NE(wrong.find("<tr class=fail><td>golden: largest error</td>"), std::string::npos);
    // The diff's scale is stated beside it, in the case's thresholds.
    EXPECT_NE(wrong.find("diff: <span class=key>"), std::string::npos);
    EXPECT_NE(wrong.find("up to 0.01569"), std::string::npos);
    EXPECT_NE(wrong.find("to 0.25"), std::string::npos);

    // Every pixel that differs is coloured, every equal one grey, in both cases; the failing
    // colours (yellow to red, magenta past hard fail) count the pixels the comparison failed.
    EXPECT_EQ(failing_colours(folder / "report", "wrong"), failing);
    failing_colours(folder / "report", "same");
}

}  // namespace
