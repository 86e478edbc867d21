// samples/08_software_raster as a test: it draws the demo character with no GL at all (run
// here with EGL made unavailable), the frames move with the clip, and bad input is one line,
// exit 2, no files.
#include "process.hpp"

#include <sinew/engine/image.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

namespace {

namespace fs = std::filesystem;
using sinew::raster::Image;
using sinew::test::bin;
using sinew::test::refused;
using sinew::test::run_program;

const std::vector<std::string> no_egl = {"__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/vendor.json",
                                         "__EGL_VENDOR_LIBRARY_DIRS=/nonexistent"};

fs::path fresh(const std::string& name) {
    const fs::path p = fs::path(SINEW_TEST_OUT) / "software_raster_sample" / name;
    fs::remove_all(p);
    return p;
}

// The demo character's material is a warm skin tone; the background is (20, 20, 26).
bool skin(const std::uint8_t* p) { return p[0] > p[1] && p[1] > p[2] && p[0] > 60; }

TEST(SoftwareRasterSample, DrawsTheDemoCharacterWithoutGl) {
    const auto out = fresh("flat");
    const auto r = run_program(bin("08_software_raster"),
                               {"--headless", "--frames", "2", "--size", "160x200", "--time", "0.1", "--fps", "4",
                                "--out", out.string()},
                               no_egl);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Image first = sinew::engine::load_image(out / "08_software_raster_0000.png");
    const Image second = sinew::engine::load_image(out / "08_software_raster_0001.png");
    ASSERT_EQ(first.width, 160);
    ASSERT_EQ(first.height, 200);
    int covered = 0;
    for (int y = 0; y < first.height; ++y)
        for (int x = 0; x < first.width; ++x) covered += skin(first.pixel(x, y));
    // Framed on its bounding sphere, the figure covers a tenth of the frame or so.
    EXPECT_GT(covered, first.width * first.height / 20);
    EXPECT_TRUE(skin(first.pixel(first.width / 2, first.height / 2))) << "the torso is at the centre";
    EXPECT_FALSE(skin(first.pixel(2, 2)));
    EXPECT_NE(first.rgba, second.rgba) << "the walk moves between frames";
}

TEST(SoftwareRasterSample, EveryModeDraws) {
    for (const char* mode : {"gouraud", "wireframe", "mask"}) {
        const auto out = fresh(mode);
        const auto r = run_program(bin("08_software_raster"), {"--demo", "--mode", mode, "--size", "64x80", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << mode << ": " << r.output;
        const Image image = sinew::engine::load_image(out / "08_software_raster_0000.png");
        int drawn = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) drawn += image.pixel(x, y)[0] > 60;
        EXPECT_GT(drawn, image.width * image.height / 30) << mode;
    }
}

struct BadCase {
    std::vector<std::string> args;
    std::string error;  // regex after "08_software_raster: "
};

TEST(SoftwareRasterSample, BadInputIsOneLineAndNoFiles) {
    const BadCase cases[] = {
        {{"--mode", "phong"}, R"(--mode: 'phong' is not flat, gouraud, wireframe or mask)"},
        {{"--clip", "run"}, R"(clip 'run' not found; the clips are: 0 'walk', 1 'idle', 2 'wave')"},
        {{"/nonexistent/hero.fbx"}, R"(import: /nonexistent/hero\.fbx: )"},
        {{"--demo", "/nonexistent/hero.fbx"}, R"(give a MODEL file or --demo, not both)"},
        {{"--camera", "1,2"}, R"(--camera: '1,2' needs 3 comma-separated numbers)"},
        {{"--shaders", "/tmp"}, R"(--shaders: this sample draws without GL shaders)"},
    };
    int index = 0;
    for (const auto& c : cases) {
        const auto out = fresh("bad_" + std::to_string(index++));
        auto args = c.args;
        args.insert(args.end(), {"--out", out.string()});
        const auto r = run_program(bin("08_software_raster"), args);
        EXPECT_TRUE(refused(r, "^08_software_raster: " + c.error));
        EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << c.error;
    }
}

}  // namespace
