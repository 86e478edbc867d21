// Bad input to the samples and the sinew command: one clear line naming what is wrong,
// exit code 2, no crash, and no files written.
#include "process.hpp"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using sinew::test::bin;
using sinew::test::refused;
using sinew::test::run_program;
using sinew::test::search;

fs::path fresh_folder(const std::string& name) {
    const fs::path p = fs::path(SINEW_TEST_OUT) / "bad_input" / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

bool empty_folder(const fs::path& p) { return !fs::exists(p) || fs::is_empty(p); }

TEST(BadInput, MissingTextureFile) {
    const auto out = fresh_folder("missing_texture");
    const auto r = run_program(bin("03_textured_cube"),
                               {"--headless", "--texture", "/nonexistent/crate.png", "--out", out.string()});
    EXPECT_TRUE(refused(r, R"(^03_textured_cube: image: /nonexistent/crate\.png: no such file)"));
    EXPECT_TRUE(empty_folder(out));
}

TEST(BadInput, ShaderSyntaxErrorNamesFileAndLine) {
    const auto out = fresh_folder("broken_shader");
    const auto shaders = fresh_folder("broken_shader_sources");
    for (const auto& e : fs::directory_iterator(fs::path(SINEW_SOURCE_DIR) / "shaders")) fs::copy(e.path(), shaders);
    {
        // Line 3 of lit.frag gets an undeclared name.
        std::ofstream broken(shaders / "lit.frag", std::ios::trunc);
        broken << "out vec4 fragColor;\nvoid main() {\n    fragColor = vec4(undeclared_thing);\n}\n";
    }
    for (const char* api : {"gl33", "gles30"}) {
        const auto r = run_program(bin("02_cube"),
                                   {"--headless", "--api", api, "--shaders", shaders.string(), "--out", out.string()});
        EXPECT_TRUE(refused(r, R"(lit\.frag:3: .*undeclared_thing)"));
    }
    EXPECT_TRUE(empty_folder(out));
}

TEST(BadInput, UnknownApi) {
    const auto out = fresh_folder("bad_api");
    const auto r = run_program(bin("01_triangle"), {"--headless", "--api", "vulkan", "--out", out.string()});
    EXPECT_TRUE(refused(r, R"(^01_triangle: --api: 'vulkan' is not gl33 or gles30)"));
    EXPECT_TRUE(empty_folder(out));
}

TEST(BadInput, ZeroSize) {
    const auto out = fresh_folder("zero_size");
    const auto r = run_program(bin("01_triangle"), {"--headless", "--size", "0x0", "--out", out.string()});
    EXPECT_TRUE(refused(r, R"(^01_triangle: --size: '0x0' must be 1\.\.16384)"));
    EXPECT_TRUE(empty_folder(out));
}

TEST(BadInput, UnwritableOutputFolder) {
    // Root may write anywhere, so the folder is made impossible instead: its parent is a file.
    const auto base = fresh_folder("unwritable");
    std::ofstream(base / "a_file") << "x";
    const auto r = run_program(bin("01_triangle"), {"--headless", "--out", (base / "a_file" / "frames").string()});
    EXPECT_TRUE(refused(r, R"(^01_triangle: --out: cannot create .*a_file/frames)"));
}

TEST(BadInput, NoEglDisplay) {
    // glvnd finds no EGL vendor library: the situation of a machine without any EGL driver.
    const auto out = fresh_folder("no_egl");
    const auto r = run_program(bin("01_triangle"), {"--headless", "--out", out.string()},
                               {"__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/vendor.json",
                                "__EGL_VENDOR_LIBRARY_DIRS=/nonexistent"});
    EXPECT_TRUE(refused(r, R"(^01_triangle: egl: no EGL display available)"));
    EXPECT_TRUE(empty_folder(out));
}

TEST(BadInput, UnknownOption) {
    const auto r = run_program(bin("01_triangle"), {"--headless", "--frobnicate", "--out", fresh_folder("unknown").string()});
    EXPECT_TRUE(refused(r, R"(^01_triangle: unknown option '--frobnicate')"));
}

TEST(BadInput, CompareMissingImage) {
    const auto r = run_program(bin("sinew"), {"compare", "/nonexistent/a.png", "/nonexistent/b.png"});
    EXPECT_TRUE(refused(r, R"(^sinew compare: image: /nonexistent/a\.png: no such file)"));
}

TEST(ValidateInput, ReportWhereNoFolderCanBeIsOneLine) {
    // A report folder under a plain file cannot be made, not even by root.
    const auto folder = fresh_folder("validate_report_unwritable");
    std::ofstream(folder / "spec.json") << R"({"cases": [{"name": "walk", "demo": true, "golden": "demo_walk_gl33.png"}]})";
    std::ofstream(folder / "blocker") << "a file";
    const std::string goldens = std::string(SINEW_SOURCE_DIR) + "/tests/golden/validate";
    auto r = run_program(bin("sinew"), {"validate", (folder / "spec.json").string(), "--golden", goldens, "--report",
                                        (folder / "blocker/report").string()});
    EXPECT_TRUE(refused(r, R"(^sinew validate: --report: cannot create .*blocker/report \()"));
    r = run_program(bin("sinew"), {"validate", (folder / "spec.json").string(), "--golden", goldens, "--report",
                                   (folder / "blocker").string()});
    EXPECT_TRUE(refused(r, R"(^sinew validate: --report: .*blocker is not a folder)"));
    EXPECT_TRUE(fs::is_regular_file(folder / "blocker"));
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++entries;
    EXPECT_EQ(entries, 2u) << "only the spec and the blocker";
}

TEST(ValidateInput, CaseThatCannotRunLeavesNoReport) {
    // The first case renders; the second names a model that is not there: exit 2 and no report
    // folder, not one with the first case's images in it.
    const auto folder = fresh_folder("validate_report_half");
    std::ofstream(folder / "spec.json") << R"({"cases": [{"name": "walk", "demo": true, "golden": "demo_walk_gl33.png"},
        {"name": "missing", "model": "no_such_model.fbx"}]})";
    const auto r = run_program(bin("sinew"), {"validate", (folder / "spec.json").string(), "--golden",
                                              std::string(SINEW_SOURCE_DIR) + "/tests/golden/validate", "--report",
                                              (folder / "report").string()});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(search(r.output, R"(sinew validate: .*no_such_model\.fbx)")) << r.output;
    EXPECT_FALSE(fs::exists(folder / "report")) << r.output;
}

}  // namespace

namespace {

// sinew render's bad input: each one line and exit 2, or a warning and a frame.
TEST(RenderInput, ModelFileThatDoesNotExist) {
    const auto out = fresh_folder("render_missing_model");
    const auto r = run_program(bin("sinew"), {"render", "/nonexistent/hero.fbx", "--out", out.string()});
    EXPECT_TRUE(refused(r, R"(^sinew render: import: /nonexistent/hero\.fbx: )"));
    EXPECT_TRUE(empty_folder(out));
}

TEST(RenderInput, ClipThatDoesNotExistListsTheClips) {
    const auto out = fresh_folder("render_missing_clip");
    const auto r = run_program(bin("sinew"), {"render", "--demo", "--clip", "run", "--out", out.string()});
    EXPECT_TRUE(refused(r, R"(^sinew render: clip 'run' not found; the clips are: 0 'walk', 1 'idle', 2 'wave')"));
    EXPECT_TRUE(empty_folder(out));
}

// The shadow options of issue 18: a cache interval below 1, a PCSS light size that is not
// positive and finite.
TEST(RenderInput, ShadowCacheAndPcssOutOfRange) {
    const std::pair<std::vector<std::string>, const char*> cases[] = {
        {{"--shadow-cache", "0"}, R"(^sinew render: --shadow-cache: '0' is outside 1\.\.1000)"},
        {{"--pcss", "-0.5"}, R"(^sinew render: --pcss: light size '-0.5' must be positive and finite)"},
        {{"--pcss", "inf"}, R"(^sinew render: --pcss: )"},
    };
    for (const auto& [flags, expected] : cases) {
        const auto out = fresh_folder("render_shadow_options");
        std::vector<std::string> args{"render", "--demo", "--cascades", "4", "--out", out.string()};
        args.insert(args.end(), flags.begin(), flags.end());
        const auto r = run_program(bin("sinew"), args);
        EXPECT_TRUE(refused(r, expected));
        EXPECT_TRUE(empty_folder(out)) << flags[0];
    }
}

TEST(RenderInput, ModelWithoutSkinRendersStatic) {
    const auto out = fresh_folder("render_static");
    const auto r = run_program(bin("sinew"), {"render", std::string(SINEW_ASSIMP_MODELS) + "/OBJ/box.obj", "--size",
                                              "64x48", "--out", out.string()});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out / "frame_0000.png"));
}

TEST(RenderInput, MissingTextureWarnsAndStillRenders) {
    // The glTF and its buffer without the PNG it names.
    const auto model = fresh_folder("render_missing_texture_model");
    const fs::path source = fs::path(SINEW_ASSIMP_MODELS) / "glTF2/BoxTextured-glTF";
    fs::copy(source / "BoxTextured.gltf", model);
    fs::copy(source / "BoxTextured0.bin", model);
    const auto out = fresh_folder("render_missing_texture");
    const auto r = run_program(bin("sinew"), {"render", (model / "BoxTextured.gltf").string(), "--size", "64x48",
                                              "--out", out.string()});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(search(r.output, R"(warning: .*CesiumLogoFlat\.png.*not found)")) << r.output;
    EXPECT_TRUE(fs::exists(out / "frame_0000.png"));
}

TEST(ValidateInput, FrameUnlikeItsGoldenFailsWithExitOne) {
    // The walking demo checked against the golden of the waving one.
    const auto folder = fresh_folder("validate_mismatch");
    std::ofstream(folder / "spec.json") << R"({"cases": [{"name": "walk", "demo": true, "clip": "walk", "time": 0.25,
        "size": [320, 240], "golden": "demo_wave_skeleton_gl33.png"}]})";
    const auto r = run_program(bin("sinew"), {"validate", (folder / "spec.json").string(), "--golden",
                                              std::string(SINEW_SOURCE_DIR) + "/tests/golden/validate", "--report",
                                              (folder / "report").string()});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_TRUE(search(r.output, R"(FAIL walk)")) << r.output;
    EXPECT_TRUE(fs::exists(folder / "report/index.html"));
    EXPECT_TRUE(fs::exists(folder / "report/walk.diff.png"));
}

TEST(ValidateInput, BrokenSpecIsOneLine) {
    const auto folder = fresh_folder("validate_broken");
    std::ofstream(folder / "spec.json") << R"({"cases": [{"name": "x", "demo": true, "size": [0, 10]}]})";
    const auto r = run_program(bin("sinew"), {"validate", (folder / "spec.json").string(), "--golden", folder.string()});
    EXPECT_TRUE(refused(r, R"(^sinew validate: .*spec\.json: case 0: 'size' must be 1\.\.8192)"));
}

}  // namespace
