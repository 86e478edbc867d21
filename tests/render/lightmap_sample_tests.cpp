// 09_lightmaps headless on both APIs: the lit frame against its golden; the one-pass and the
// handbook's two-pass frames agree; baked light against the unlit frame (shadowed ground dark,
// lit ground near the baked irradiance); the character's real-time shadow on the baked ground;
// the baked and the real-time cascades' sun shadows agree on at least 98% of the ground; the
// cache is reused and --bake rebakes; bad flags give one line and exit 2.
#include "process.hpp"

#include <sinew/engine/image.hpp>
#include <sinew/tooling/image_compare.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using sinew::engine::Image;
using sinew::test::bin;
using sinew::test::run_program;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;
namespace fs = std::filesystem;

constexpr int width = 320, height = 200;

double luminance(const Image& image, int x, int y) {
    const auto* p = image.pixel(x, y);
    return (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
}

class LightmapSample : public ::testing::TestWithParam<const char*> {
protected:
    // One frame of the sample at a time (1 s by default) into OUT/lightmap/<api>/<name>, the lightmap cache
    // shared by every run of the API (baked by the first). Each call names its own folder: the
    // tests run in parallel, and one would empty another's.
    Image frame(const std::string& name, std::vector<std::string> flags, const char* time = "1.0") {
        const fs::path folder = root() / name;
        fs::remove_all(folder);
        fs::create_directories(folder);
        // The cache lives in --out: copy the shared one in when there is one.
        if (fs::exists(root() / "cache" / "lightmap.exr"))
            fs::copy(root() / "cache" / "lightmap.exr", folder / "lightmap.exr");
        std::vector<std::string> args{"--headless", "--frames", "1", "--time", time, "--size",
                                      std::to_string(width) + "x" + std::to_string(height), "--api", GetParam(),
                                      "--out", folder.string()};
        args.insert(args.end(), flags.begin(), flags.end());
        const auto run = run_program(bin("09_lightmaps"), args);
        EXPECT_EQ(run.exit_code, 0) << run.output;
        last_output_ = run.output;
        // A run that had to bake (no cache yet, or a stale one) leaves the fresh map for the next.
        if (run.output.find("09_lightmaps: baked ") != std::string::npos && fs::exists(folder / "lightmap.exr")) {
            // Copied beside it and renamed over it: CTest runs these tests two at a time, and
            // another one may be copying the cache out meanwhile.
            fs::create_directories(root() / "cache");
            const fs::path part = root() / "cache" / ("lightmap.exr." + name);
            fs::copy(folder / "lightmap.exr", part, fs::copy_options::overwrite_existing);
            fs::rename(part, root() / "cache" / "lightmap.exr");
        }
        return sinew::engine::load_image(folder / "09_lightmaps_0000.png");
    }
    fs::path root() const { return fs::path(SINEW_TEST_OUT) / "lightmap" / GetParam(); }
    std::string last_output_;
};

TEST_P(LightmapSample, OnePassAndTwoPassMatchTheGoldenAndEachOther) {
    const Image one = frame("one_pass", {"--method", "one-pass"});
    const Image two = frame("two_pass", {"--method", "two-pass"});
    ASSERT_EQ(one.width, width);
    // The same light through a second UV set or through blending: both multiply the same two
    // 8-bit values; the framebuffer's rounding of the first pass may move a channel by 1/255.
    const auto c = sinew::tooling::compare_images(two, one, 2.0 / 255.0);
    EXPECT_LE(sinew::tooling::failing_percent(c), 0.5) << "max error " << c.max_error << " at " << c.max_x << ", " << c.max_y;

    // The golden, with the thresholds of the other samples: 4/255 a channel on up to 0.5% of
    // the pixels (edge rounding on another llvmpipe), none past 64/255 (something moved).
    const sinew::tooling::CompareThresholds t{4.0 / 255.0, 0.5, 64.0 / 255.0};
    const std::string golden_name = std::string("09_lightmaps_") + GetParam();
    const fs::path golden = fs::path(SINEW_SOURCE_DIR) / "tests/golden" / (golden_name + ".png");
    if (const char* update = std::getenv("SINEW_UPDATE_GOLDEN"); update && std::string(update) == "1") {
        ASSERT_FALSE(HasFailure()) << "not writing golden " << golden;
        sinew::engine::save_image(one, golden);
        GTEST_SKIP() << "wrote golden " << golden;
    }
    ASSERT_TRUE(fs::exists(golden)) << "no golden " << golden << " (SINEW_UPDATE_GOLDEN=1 makes it)";
    const auto g = sinew::tooling::compare_images(one, sinew::engine::load_image(golden), t);
    if (!sinew::tooling::passes(g, t)) {
        const fs::path out = fs::path(SINEW_TEST_OUT) / "golden";
        fs::create_directories(out);
        sinew::engine::save_image(one, out / (golden_name + ".actual.png"));
        sinew::engine::save_image(sinew::tooling::difference_image(one, sinew::engine::load_image(golden), t),
                                  out / (golden_name + ".diff.png"));
        ADD_FAILURE() << golden_name << ": " << g.failing_pixels << " pixels off, max error " << g.max_error
                      << "; actual and diff in " << out;
    }
}

TEST_P(LightmapSample, BakedAndRealTimeSunShadowsAgreeOnTheGround) {
    const Image baked = frame("baked_shadow", {"--show", "baked-shadow"});
    const Image realtime = frame("realtime_shadow", {"--show", "realtime-shadow"});
    int ground = 0, agree = 0, shadowed = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const auto *b = baked.pixel(x, y), *r = realtime.pixel(x, y);
            // g marks the ground in both; r is the sun's visibility.
            if (b[1] < 128 || r[1] < 128) continue;
            ++ground;
            const bool baked_shadow = b[0] < 128, realtime_shadow = r[0] < 128;
            agree += baked_shadow == realtime_shadow;
            shadowed += baked_shadow;
        }
    ASSERT_GT(ground, width * height / 3) << "the ground fills most of the frame";
    EXPECT_GT(shadowed, ground / 100) << "the boxes' shadows are on it";
    const double percent = 100.0 * agree / ground;
    std::printf("baked vs real-time sun shadow: %.2f%% of %d ground pixels agree (%d baked shadowed)\n", percent, ground, shadowed);
    EXPECT_GE(percent, 98.0);

    // The lit frame against the unlit one: the baked light the ground took. Where the bake saw
    // no sun it keeps the ambient sky times AO (0.22..0.3 at most); in the sun about
    // 0.9 cos(45 deg) = 0.64 more, plus the warm point light near the front.
    const Image lit = frame("lit", {"--no-character"});
    const Image unlit = frame("unlit", {"--show", "unlit", "--no-character"});
    std::vector<double> in_shadow, in_sun;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const auto* b = baked.pixel(x, y);
            if (b[1] < 128 || (b[0] > 10 && b[0] < 245)) continue;  // ground, clearly in or out
            const double base = luminance(unlit, x, y);
            if (base < 0.2) continue;
            (b[0] < 128 ? in_shadow : in_sun).push_back(luminance(lit, x, y) / base);
        }
    ASSERT_GT(in_shadow.size(), 100u);
    const double shadow_light = median(in_shadow), sun_light = median(in_sun);
    std::printf("baked light on the ground: %.3f in shadow, %.3f in the sun\n", shadow_light, sun_light);
    EXPECT_GT(shadow_light, 0.12);
    EXPECT_LT(shadow_light, 0.32);
    EXPECT_GT(sun_light, 0.8);
    EXPECT_LT(sun_light, 1.0);
}

TEST_P(LightmapSample, TheCharactersRealTimeShadowFallsOnTheBakedGround) {
    const Image ground_mask = frame("mask", {"--show", "baked-shadow"});
    // Ground pixels the character darkens (its shadow) or brightens (its body over dark
    // ground), in the baked sun and in the baked shade.
    struct Counts {
        int darker_in_sun = 0, darker_in_shade = 0, shade = 0;
    };
    const auto compare = [&](const char* time) {
        const Image with = frame(std::string("character_") + time, {}, time);
        const Image without = frame(std::string("no_character_") + time, {"--no-character"}, time);
        Counts c;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const auto* m = ground_mask.pixel(x, y);
                if (m[1] < 128 || (m[0] > 10 && m[0] < 245)) continue;
                const double d = luminance(with, x, y) - luminance(without, x, y);
                if (m[0] >= 245) {
                    c.darker_in_sun += d < -0.15;
                } else {
                    ++c.shade;
                    c.darker_in_shade += d < -0.03;
                }
            }
        std::printf("t = %s s: the character darkens %d pixels of sunlit ground and %d of %d in the baked shade\n", time,
                    c.darker_in_sun, c.darker_in_shade, c.shade);
        return c;
    };
    // At 1 s it walks in the open: its shadow is on sunlit baked ground, and the ground in the
    // baked shade stays as it was.
    const Counts open = compare("1.0");
    EXPECT_GT(open.darker_in_sun, 150) << "no real-time shadow of the character on the baked ground";
    EXPECT_LT(open.darker_in_shade, 10);
    // Where the boxes' baked and real-time shadows overlap, the cascades must not darken the
    // ground again (lightmap.frag takes off only the sun's share the bake saw): the static
    // scene with cascades is the static scene without them, bar the few pixels along shadow
    // edges where the two disagree (the agreement test bounds those to 2% of the ground).
    const Image cascades = frame("lit_cascades", {"--no-character"});
    const Image baked_only = frame("lit_no_cascades", {"--no-character", "--cascades", "0"});
    const auto c = sinew::tooling::compare_images(cascades, baked_only, 3.0 / 255.0);
    std::printf("static scene with and without cascades: %.2f%% of the pixels differ, max %.3f\n",
                sinew::tooling::failing_percent(c), c.max_error);
    EXPECT_LT(sinew::tooling::failing_percent(c), 0.5);
    // And in the baked shade itself none (a second darkening would blacken all of it).
    int shade = 0, changed = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const auto* m = ground_mask.pixel(x, y);
            if (m[1] < 128 || m[0] > 10) continue;
            ++shade;
            changed += std::abs(luminance(cascades, x, y) - luminance(baked_only, x, y)) > 3.0 / 255.0;
        }
    std::printf("baked shade: %d of %d pixels change with the cascades\n", changed, shade);
    EXPECT_GT(shade, 200);
    EXPECT_LT(changed, shade / 20);
}

TEST_P(LightmapSample, CachedMapIsReusedAndBakeRebakes) {
    const fs::path folder = root() / "cache_runs";
    fs::remove_all(folder);
    const std::vector<std::string> common{"--headless", "--size", "64x48", "--api", GetParam(), "--no-character", "--out", folder.string()};
    const auto first = run_program(bin("09_lightmaps"), common);
    ASSERT_EQ(first.exit_code, 0) << first.output;
    EXPECT_THAT(first.output, HasSubstr("09_lightmaps: baked "));
    EXPECT_TRUE(fs::exists(folder / "lightmap.exr"));
    EXPECT_TRUE(fs::exists(folder / "lightmap.png"));
    const auto second = run_program(bin("09_lightmaps"), common);
    EXPECT_THAT(second.output, HasSubstr("09_lightmaps: reused the cached lightmap"));
    auto flags = common;
    flags.push_back("--bake");
    const auto third = run_program(bin("09_lightmaps"), flags);
    EXPECT_THAT(third.output, HasSubstr("09_lightmaps: baked "));
    // A cache from something else (here: not an EXR at all) is not used.
    {
        std::FILE* f = std::fopen((folder / "lightmap.exr").c_str(), "w");
        std::fputs("not an image", f);
        std::fclose(f);
    }
    const auto fourth = run_program(bin("09_lightmaps"), common);
    EXPECT_EQ(fourth.exit_code, 0) << fourth.output;
    EXPECT_THAT(fourth.output, HasSubstr("09_lightmaps: baked "));
}

TEST_P(LightmapSample, BadFlagsGiveOneLineAndExitTwo) {
    const fs::path folder = root() / "bad";
    const auto run = [&](std::vector<std::string> flags) {
        std::vector<std::string> args{"--headless", "--api", GetParam(), "--out", folder.string()};
        args.insert(args.end(), flags.begin(), flags.end());
        return run_program(bin("09_lightmaps"), args);
    };
    auto r = run({"--method", "three-pass"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "09_lightmaps: --method: 'three-pass' is not one-pass, two-pass or alternate\n");
    r = run({"--show", "realtime-shadow", "--cascades", "0"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.output, "09_lightmaps: --show realtime-shadow needs real-time shadows (--cascades 1 or more)\n");
    r = run({"--cascades", "9"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.output, MatchesRegex("09_lightmaps: --cascades: .*\n"));
}

INSTANTIATE_TEST_SUITE_P(Apis, LightmapSample, ::testing::Values("gl33", "gles30"));

// ---- sinew bake
std::vector<std::string> files_in(const fs::path& folder) {
    std::vector<std::string> names;
    if (fs::exists(folder))
        for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(BakeCommand, DemoWritesTheExrAndThePreview) {
    const fs::path out = fs::path(SINEW_TEST_OUT) / "lightmap" / "bake_demo";
    fs::remove_all(out);
    const auto r = run_program(bin("sinew"), {"bake", "--demo", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_THAT(r.output, MatchesRegex("wrote .*/lightmap.exr and lightmap.png: 372x156 atlas, 37 charts, 44438 texels, .*\n"));
    EXPECT_THAT(files_in(out), ::testing::ElementsAre("lightmap.exr", "lightmap.png"));
    const Image preview = sinew::engine::load_image(out / "lightmap.png");
    EXPECT_EQ(preview.width, 372);
    EXPECT_EQ(preview.height, 156);
}

TEST(BakeCommand, ModelFileStaticMeshes) {
    const fs::path out = fs::path(SINEW_TEST_OUT) / "lightmap" / "bake_model";
    fs::remove_all(out);
    const auto r = run_program(bin("sinew"), {"bake", std::string(SINEW_ASSIMP_MODELS) + "/OBJ/box.obj", "--density", "16",
                                              "--ao", "4", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // A cube: six faces, six charts.
    EXPECT_THAT(r.output, HasSubstr("lightmap.png: "));
    EXPECT_THAT(r.output, HasSubstr(", 6 charts, "));
}

// Without --density a model's surface gets about 65536 texels whatever its units: huesitos.fbx
// is some 540 units across (centimetres), where the demo's 8 texels a unit made a 67M-texel
// atlas that baked for hours; the 0.5-unit box.obj got a few dozen texels.
TEST(BakeCommand, ModelWithoutDensityGetsOneForItsSize) {
    const fs::path out = fs::path(SINEW_TEST_OUT) / "lightmap" / "bake_model_density";
    for (const char* model : {"/FBX/huesitos.fbx", "/OBJ/box.obj"}) {
        fs::remove_all(out);
        const auto r = run_program(bin("sinew"), {"bake", std::string(SINEW_ASSIMP_MODELS) + model, "--all-meshes", "--ao", "4",
                                                  "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << r.output;
        std::vector<std::string> texels;
        ASSERT_TRUE(sinew::test::search(r.output, "density [0-9.e+-]+ texels per unit \\(about 65536 texels.*\n.* atlas, [0-9]+ charts, ([0-9]+) texels",
                                        &texels))
            << r.output;
        // Interior texels: the surface's 65536 plus each chart's partly covered rows and columns.
        EXPECT_GE(std::stoi(texels[1]), 65536) << model;
        EXPECT_LE(std::stoi(texels[1]), 2 * 65536) << model;
    }
}

TEST(BakeCommand, BadInputIsOneLineExitTwoAndNoFile) {
    const fs::path root = fs::path(SINEW_TEST_OUT) / "lightmap" / "bake_bad";
    fs::remove_all(root);
    fs::create_directories(root);
    const auto expect_error = [&](std::vector<std::string> args, const std::string& line) {
        args.insert(args.begin(), "bake");
        const auto r = run_program(bin("sinew"), args);
        EXPECT_EQ(r.exit_code, 2) << r.output;
        EXPECT_EQ(r.output, line + "\n");
    };
    for (const char* density : {"0", "-1"})
        expect_error({"--demo", "--density", density, "--out", (root / "density").string()},
                     std::string("sinew bake: lightmap: texel density '") + density + "' is not a finite positive number of texels per unit");
    // The command line refuses what is not a finite number before the baker sees it.
    for (const char* density : {"nan", "inf"})
        expect_error({"--demo", "--density", density, "--out", (root / "density").string()},
                     std::string("sinew bake: --density: '") + density + "' is not a finite number");
    EXPECT_TRUE(files_in(root / "density").empty());
    std::ofstream(root / "a_file") << "not a folder";
    expect_error({"--demo", "--out", (root / "a_file" / "maps").string()},
                 "sinew bake: --out: cannot create " + (root / "a_file" / "maps").string() + " (Not a directory)");
    expect_error({"--demo"}, "sinew bake: needs --out DIR");
    // spider.obj has slivers: named, with the way round it.
    expect_error({std::string(SINEW_ASSIMP_MODELS) + "/OBJ/spider.obj", "--out", (root / "spider").string()},
                 "sinew bake: lightmap: mesh 'Zahn': triangle 0 is degenerate (zero area)");
    EXPECT_TRUE(files_in(root / "spider").empty());
    expect_error({(root / "missing.obj").string(), "--out", (root / "missing").string()},
                 "sinew bake: import: " + (root / "missing.obj").string() + ": Unable to open file \"" + (root / "missing.obj").string() + "\".");
}

}  // namespace
