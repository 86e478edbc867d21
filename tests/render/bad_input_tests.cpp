// Bad input to the samples and the sinew command: one clear line naming what is wrong,
// exit code 2, no crash, and no files written.
#include "process.hpp"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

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
        // The sample makes its --out folder before it compiles anything, and takes it away again.
        const auto r = run_program(bin("02_cube"), {"--headless", "--api", api, "--shaders", shaders.string(), "--out",
                                                    (out / "frames").string()});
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
    const auto r = run_program(bin("01_triangle"), {"--headless", "--out", (out / "frames").string()},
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
    // Shadow flags on a frame without shadows mean nothing, so they are refused, not ignored.
    const std::pair<std::string, const char*> flags[] = {
        {"--pcf", "1"}, {"--lambda", "0.5"}, {"--shadow-size", "512"}, {"--shadow-cache", "2"}, {"--pcss", "1"}};
    for (const auto& [flag, value] : flags) {
        const auto out = fresh_folder("render_shadow_flag_without_cascades") / "out";
        const auto r = run_program(bin("sinew"), {"render", "--demo", flag, value, "--out", out.string()});
        EXPECT_TRUE(refused(r, std::string("^sinew render: ") + flag + ": only with --cascades M"));
        EXPECT_FALSE(fs::exists(out)) << flag;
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
    EXPECT_TRUE(refused(r, R"(^sinew validate: .*spec\.json: case 0: 'size' must be a whole number 1\.\.8192)"));
}

// Specs that were accepted as something else: a golden outside --golden (which --update would
// write), unknown keys, text after the JSON, thresholds out of range, numbers that wrapped when
// read as int, a camera or checks of the wrong kind.
TEST(ValidateInput, SpecsThatMeanSomethingElseAreRefused) {
    const auto folder = fresh_folder("validate_strict");
    const std::pair<const char*, const char*> cases[] = {
        {R"({"cases": [{"name": "x", "demo": true, "golden": "../x.png"}]})", "'golden' must be a file name inside"},
        {R"({"cases": [{"name": "x", "demo": true, "golden": "/tmp/x.png"}]})", "'golden' must be a file name inside"},
        {R"({"cases": [{"name": "x", "demo": true, "frobnicate": 1}]})", "unknown key 'frobnicate'"},
        {R"({"cases": [{"name": "x", "demo": true}], "more": 1})", "unknown key 'more'"},
        {R"({"cases": [{"name": "x", "demo": true}]} junk)", "not JSON"},
        {R"({"cases": [{"name": "x", "demo": true, "thresholds": {"fail_percent": -5}}]})", "fail_percent must be 0\\.\\.100"},
        {R"({"cases": [{"name": "x", "demo": true, "thresholds": {"failing": 1}}]})", "unknown threshold 'failing'"},
        {R"({"cases": [{"name": "x", "demo": true, "cascades": 4, "shadow_size": 1e12}]})", "'shadow_size' must be a whole number"},
        {R"({"cases": [{"name": "x", "demo": true, "clip": 1e30}]})", "'clip' must be a whole number"},
        {R"({"cases": [{"name": "x", "demo": true, "clip": ""}]})", "'clip' is empty"},
        {R"({"cases": [{"name": "x", "demo": true, "camera": "front"}]})", "'camera' must be"},
        {R"({"cases": [{"name": "x", "demo": true, "checks": "covers_pose"}]})", "'checks' must be a list"},
        {R"({"cases": [{"name": "x", "demo": true, "cascades": 4, "lambda": 3}]})", "'lambda' must be 0\\.\\.1"},
        {R"({"cases": [{"name": "x", "demo": true, "stable": false}]})", "'stable' only with \"cascades\" > 0"},
    };
    for (const auto& [spec, message] : cases) {
        std::ofstream(folder / "spec.json", std::ios::trunc) << spec;
        const auto r = run_program(bin("sinew"), {"validate", (folder / "spec.json").string(), "--golden",
                                                  (folder / "golden").string(), "--update"});
        EXPECT_TRUE(refused(r, std::string("^sinew validate: .*spec\\.json.*") + message)) << spec;
    }
    EXPECT_FALSE(fs::exists(folder / "x.png"));
    EXPECT_TRUE(empty_folder(folder / "golden"));
    const auto r = run_program(bin("sinew"), {"validate", folder.string(), "--golden", folder.string()});
    EXPECT_TRUE(refused(r, "^sinew validate: .*validate_strict: is a folder, not a spec file"));
}

// --update writes the goldens once every case has run: a case that cannot leaves them all.
TEST(ValidateInput, UpdateWritesNoGoldenWhenALaterCaseFails) {
    const auto folder = fresh_folder("validate_update_all");
    std::ofstream(folder / "spec.json") << R"({"cases": [{"name": "walk", "demo": true, "size": [32, 24]},
                                                         {"name": "gone", "model": "/nonexistent/gone.gltf"}]})";
    const auto r = run_program(bin("sinew"), {"validate", (folder / "spec.json").string(), "--golden",
                                              (folder / "golden").string(), "--update"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("sinew validate: case 'gone': import: /nonexistent/gone.gltf"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(folder / "golden/walk.png"));
}

// Outputs that are not plain files: a pipe or device is not replaced by the rename (a pose to
// /dev/full once turned it into a file and exited 0), a folder is refused before anything is
// written, and one that stood there is left as it was.
TEST(OutputInput, NotAPlainFileIsRefusedAndLeftAsItWas) {
    const auto folder = fresh_folder("output_not_a_file");
    const fs::path fifo = folder / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    auto r = run_program(bin("sinew"), {"pose", "--demo", "--obj", fifo.string()});
    EXPECT_TRUE(refused(r, "^sinew pose: --obj: .*pipe is not a regular file"));
    EXPECT_TRUE(fs::is_fifo(fifo));
    fs::create_directories(folder / "joints");
    r = run_program(bin("sinew"), {"pose", "--demo", "--obj", (folder / "q.obj").string(), "--joints", (folder / "joints").string()});
    EXPECT_TRUE(refused(r, "^sinew pose: --joints: .*joints is a folder"));
    EXPECT_FALSE(fs::exists(folder / "q.obj"));
    r = run_program(bin("sinew"), {"pose", "--demo", "--obj", (folder / "x").string(), "--joints", (folder / "x").string()});
    EXPECT_TRUE(refused(r, "^sinew pose: --obj and --joints: both name"));
    EXPECT_FALSE(fs::exists(folder / "x"));

    fs::create_directories(folder / "out/frame_0000.png");
    r = run_program(bin("sinew"), {"render", "--demo", "--size", "32x24", "--out", (folder / "out").string()});
    EXPECT_TRUE(refused(r, "^sinew render: --out: image: .*frame_0000\\.png: is a folder"));
    EXPECT_TRUE(fs::is_directory(folder / "out/frame_0000.png"));
    const fs::path image = fs::path(SINEW_SOURCE_DIR) / "docs/images/candy_wrapper.png";
    r = run_program(bin("sinew"), {"compare", image.string(), image.string(), "--diff", fifo.string()});
    EXPECT_TRUE(refused(r, "^sinew compare: image: .*pipe: is not a regular file"));
    EXPECT_TRUE(fs::is_fifo(fifo));
}

// The diagram is written only once the report's folder is known to take files, and goes again
// when the report fails after it.
TEST(OutputInput, CascadeDiagramLeavesNothingWhenTheReportCannotBeWritten) {
    const auto folder = fresh_folder("cascades_diagram_report");
    std::ofstream(folder / "blocker") << "a file where the report's folder would go";
    const auto r = run_program(bin("sinew"), {"cascades", "--diagram", (folder / "d.png").string(), "--report",
                                              (folder / "blocker/report").string()});
    EXPECT_TRUE(refused(r, "^sinew cascades: --report: "));
    EXPECT_FALSE(fs::exists(folder / "d.png"));
}

// What the libraries underneath say on their own does not make a second line: Assimp's OpenDDL
// parser writes to std::cerr inside the importer's process, and OpenImageIO stacks a line per
// layer for a truncated PNG (libpng itself still prints one "libpng error:" line to stderr
// before OpenImageIO sees it, which no caller can turn off).
TEST(OutputInput, LibraryChatterIsNotASecondLine) {
    const fs::path ogex = "/usr/share/assimp/models/OpenGEX/empty_camera.ogex";
    auto r = run_program(bin("sinew"), {"info", ogex.string()});
    EXPECT_TRUE(refused(r, "^sinew info: import: .*empty_camera\\.ogex: "));
    EXPECT_FALSE(search(r.output, "DDLNode"));

    const auto folder = fresh_folder("library_chatter");
    const fs::path image = fs::path(SINEW_SOURCE_DIR) / "docs/images/candy_wrapper.png";
    {
        std::ifstream in(image, std::ios::binary);
        std::string bytes(3000, '\0');
        in.read(bytes.data(), std::streamsize(bytes.size()));
        std::ofstream(folder / "truncated.png", std::ios::binary) << bytes;
    }
    r = run_program(bin("sinew"), {"compare", (folder / "truncated.png").string(), image.string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(search(r.output, "(^|\n)sinew compare: image: .*truncated\\.png: Read error: hit end of file\n$")) << r.output;
    EXPECT_FALSE(search(r.output, "PNG library error")) << r.output;
}

TEST(OutputInput, NumbersOutOfRangeAndEmptyNamesAreRefused) {
    const auto folder = fresh_folder("numbers_out_of_range");
    const fs::path image = fs::path(SINEW_SOURCE_DIR) / "docs/images/candy_wrapper.png";
    auto r = run_program(bin("sinew"), {"compare", image.string(), image.string(), "--hard-fail", "-1"});
    EXPECT_TRUE(refused(r, "^sinew compare: thresholds: hard_fail must be 0\\.\\.1"));
    // 1e30 texels a unit once wrapped to a 36x32 lightmap.
    // The bake fails after its --out folders were made (to prove they take files): they go again.
    r = run_program(bin("sinew"), {"bake", "--demo", "--density", "1e30", "--out", (folder / "bake/maps").string()});
    EXPECT_TRUE(refused(r, "^sinew bake: lightmap: .*lower the texel density"));
    EXPECT_FALSE(fs::exists(folder / "bake"));
    r = run_program(bin("sinew"), {"render", "--demo", "--clip", "", "--size", "32x24", "--out", (folder / "render").string()});
    EXPECT_TRUE(refused(r, "^sinew render: --clip: empty"));
    EXPECT_FALSE(fs::exists(folder / "render"));
    r = run_program(bin("sinew"), {"compare", image.string(), folder.string()});
    EXPECT_TRUE(refused(r, "^sinew compare: image: .*numbers_out_of_range: is a folder, not an image"));
    r = run_program(bin("sinew"), {"info", folder.string()});
    EXPECT_TRUE(refused(r, "^sinew info: .*numbers_out_of_range: is a folder, not a model file"));
    r = run_program(bin("sinew"), {"frobnicate"});
    EXPECT_TRUE(refused(r, "^sinew: unknown command 'frobnicate'"));
}

}  // namespace
