// import::load_isolated: the same Model as load() for real files, the same error text for bad
// ones, and one error line where load() itself would take the process down (a file that makes
// Debian's Assimp 5.2.5 crash, a time limit, a memory limit). And the Model's binary form
// (animation::to_bytes) checked on read: every truncation and every damaged byte is refused.
#include <sinew/animation/error.hpp>
#include <sinew/animation/model_binary.hpp>
#include <sinew/import/load.hpp>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using namespace sinew;

namespace {

const std::string models = SINEW_ASSIMP_MODELS;

std::string out_dir() {
    std::filesystem::create_directories(SINEW_TEST_OUT);
    return SINEW_TEST_OUT;
}

std::string error_of(auto&& load) {
    try {
        (void)load();
    } catch (const Error& e) {
        return e.what();
    }
    return "(loaded)";
}

template <class V>
void expect_same_track(const animation::TrackView<V>& a, const animation::TrackView<V>& b) {
    ASSERT_EQ(a.times.size(), b.times.size());
    ASSERT_EQ(a.values.size(), b.values.size());
    EXPECT_EQ(a.interpolation, b.interpolation);
    for (std::size_t k = 0; k < a.times.size(); ++k) EXPECT_EQ(a.times[k], b.times[k]);
    for (std::size_t k = 0; k < a.values.size(); ++k)
        for (int i = 0; i < V::length(); ++i) EXPECT_NEAR(a.values[k][i], b.values[k][i], 1e-7f);
}

// Field by field; rotations are normalised again on arrival, so they may differ in the last bit.
void expect_same_model(const animation::Model& a, const animation::Model& b) {
    EXPECT_EQ(a.source, b.source);
    ASSERT_EQ(a.skeleton.size(), b.skeleton.size());
    for (std::size_t j = 0; j < a.skeleton.size(); ++j) {
        EXPECT_EQ(a.skeleton.name(j), b.skeleton.name(j));
        EXPECT_EQ(a.skeleton.parent(j), b.skeleton.parent(j));
        EXPECT_EQ(a.skeleton.rest()[j].translation, b.skeleton.rest()[j].translation);
        EXPECT_EQ(a.skeleton.inverse_bind()[j], b.skeleton.inverse_bind()[j]);
    }
    ASSERT_EQ(a.clips.size(), b.clips.size());
    for (std::size_t c = 0; c < a.clips.size(); ++c) {
        EXPECT_EQ(a.clips[c].name(), b.clips[c].name());
        EXPECT_EQ(a.clips[c].duration(), b.clips[c].duration());
        for (std::size_t j = 0; j < a.skeleton.size(); ++j) {
            expect_same_track(a.clips[c].translation(j), b.clips[c].translation(j));
            expect_same_track(a.clips[c].rotation(j), b.clips[c].rotation(j));
            expect_same_track(a.clips[c].scale(j), b.clips[c].scale(j));
        }
    }
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (std::size_t m = 0; m < a.meshes.size(); ++m) {
        const auto &x = a.meshes[m], &y = b.meshes[m];
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.node, y.node);
        EXPECT_EQ(x.material, y.material);
        EXPECT_EQ(x.positions, y.positions);
        EXPECT_EQ(x.normals, y.normals);
        EXPECT_EQ(x.uvs, y.uvs);
        EXPECT_EQ(x.joint_slots, y.joint_slots);
        EXPECT_EQ(x.weights, y.weights);
        EXPECT_EQ(x.indices, y.indices);
        EXPECT_EQ(x.joints, y.joints);
        EXPECT_EQ(x.inverse_bind, y.inverse_bind);
    }
    ASSERT_EQ(a.materials.size(), b.materials.size());
    for (std::size_t m = 0; m < a.materials.size(); ++m) {
        EXPECT_EQ(a.materials[m].name, b.materials[m].name);
        EXPECT_EQ(a.materials[m].base_color, b.materials[m].base_color);
        EXPECT_EQ(a.materials[m].base_color_texture, b.materials[m].base_color_texture);
        EXPECT_EQ(a.materials[m].embedded_texture, b.materials[m].embedded_texture);
    }
    ASSERT_EQ(a.textures.size(), b.textures.size());
    for (std::size_t t = 0; t < a.textures.size(); ++t) EXPECT_EQ(a.textures[t].bytes, b.textures[t].bytes);
    EXPECT_EQ(a.warnings, b.warnings);
}

// The first 2000 bytes of a Half-Life model from assimp-testmodels: Assimp 5.2.5's HL1 MDL
// reader reads past the end of the buffer and dies with SIGSEGV (found by fuzz_isolated).
std::string truncated_mdl() {
    std::ifstream in(models + "/MDL/MDL (HL1)/unnamed_bones.mdl", std::ios::binary);
    std::vector<char> bytes(std::istreambuf_iterator<char>(in), {});
    EXPECT_GT(bytes.size(), 2000u);
    bytes.resize(2000);
    const std::string path = out_dir() + "/truncated_unnamed_bones.mdl";
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return path;
}

// Under AddressSanitizer the read past the buffer is caught by its strlen interceptor, which
// reports and exits 1, before it can fault. (GCC says ASan is on with __SANITIZE_ADDRESS__,
// clang with __has_feature.)
#if defined(__SANITIZE_ADDRESS__)
#define SINEW_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SINEW_TEST_ASAN 1
#endif
#endif
#if defined(SINEW_TEST_ASAN)
#define crash_text "exit status 1 without a reply"
constexpr bool address_sanitizer = true;
#else
#define crash_text "signal 11"
constexpr bool address_sanitizer = false;
#endif

// Limits valid by their own checks but past what the arithmetic holds: a time limit of 1e10 s
// was a duration_cast out of int64's range (UB), and 2^44 MiB wrapped the address-space limit
// to nothing (the importer died with signal 11). Both are no limit.
TEST(ImportIsolated, LimitsPastTheirArithmeticAreNoLimit) {
    const std::string file = std::string(SINEW_ASSIMP_MODELS) + "/glTF2/simple_skin/simple_skin.gltf";
    for (const double seconds : {1e10, 1e300}) {
        import::Isolation isolation;
        isolation.seconds = seconds;
        EXPECT_NO_THROW(import::load_isolated(file, {}, isolation)) << seconds;
    }
    import::Isolation isolation;
    isolation.memory_mib = std::size_t(1) << 44;
    EXPECT_NO_THROW(import::load_isolated(file, {}, isolation));
}

}  // namespace

TEST(ImportIsolated, SameModelAsInProcessForRealFiles) {
    for (const char* file : {"glTF2/simple_skin/simple_skin.gltf", "FBX/huesitos.fbx", "X/anim_test.x",
                             "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf", "BVH/01_01.bvh"}) {
        SCOPED_TRACE(file);
        const std::string path = models + "/" + file;
        const animation::Model in_process = import::load(path);
        const animation::Model isolated = import::load_isolated(path);
        expect_same_model(in_process, isolated);
    }
}

TEST(ImportIsolated, RefusalsKeepLoadsText) {
    for (const std::string& path : {models + "/invalid/OutOfMemory.off", out_dir() + "/no_such_file.fbx",
                                    models + "/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.bin"}) {
        SCOPED_TRACE(path);
        const std::string in_process = error_of([&] { return import::load(path); });
        EXPECT_EQ(in_process.rfind("import: " + path + ": ", 0), 0u) << in_process;
        EXPECT_EQ(error_of([&] { return import::load_isolated(path); }), in_process);
    }
}

// Both run in a fresh process (GoogleTest's threadsafe death-test style re-executes the test
// binary): Assimp's read past the buffer faults on a fresh heap, and the memory limit counts
// address space added to what the parent had mapped, which a heap grown by earlier tests would
// hide.
TEST(ImportIsolated, AnImporterCrashIsOneErrorLine) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const std::string path = truncated_mdl();
    EXPECT_EXIT(
        {
            std::fprintf(stderr, "[%s]\n", error_of([&] { return import::load_isolated(path); }).c_str());
            std::exit(0);
        },
        testing::ExitedWithCode(0), "\\[import: .*truncated_unnamed_bones.mdl: the importer crashed \\(" crash_text "\\)\\]");
    // And the same file takes a process down when loaded in it.
    EXPECT_EXIT((void)import::load(path), [](int status) { return !WIFEXITED(status) || WEXITSTATUS(status) != 0; }, "");
}

TEST(ImportIsolated, TheTimeLimitStopsTheImporter) {
    // The largest skinned file of assimp-testmodels takes far more than 1 ms to read (about
    // 13 ms on a quiet machine of the CI's kind, which read it within the 20 ms this test once
    // allowed).
    const std::string path = models + "/X/BCN_Epileptic.X";
    import::Isolation quick;
    quick.seconds = 0.001;
    EXPECT_EQ(error_of([&] { return import::load_isolated(path, {}, quick); }), "import: " + path + ": the importer ran past 0.001 s");
}

TEST(ImportIsolated, TheMemoryLimitStopsTheImporter) {
    const std::string path = models + "/X/BCN_Epileptic.X";
    if (address_sanitizer)
        GTEST_SKIP() << "AddressSanitizer maps its own memory and reports, instead of failing, an allocation past "
                        "RLIMIT_AS; the plain build runs this test";
    import::Isolation small;
    small.memory_mib = 1;
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_EXIT(
        {
            std::fprintf(stderr, "[%s]\n", error_of([&] { return import::load_isolated(path, {}, small); }).c_str());
            std::exit(0);
        },
        testing::ExitedWithCode(0), "\\[import: .*BCN_Epileptic.X: the importer ran out of memory \\(limit 1 MiB\\)\\]");
}

TEST(ImportIsolated, BadIsolationSettingsAreRefused) {
    import::Isolation never;
    never.seconds = 0;
    const std::string path = models + "/X/anim_test.x";
    EXPECT_EQ(error_of([&] { return import::load_isolated(path, {}, never); }),
              "import: " + path + ": isolation.seconds is 0, it must be a time > 0");
}

TEST(ModelBinary, EveryTruncationAndEveryDamagedByteIsRefused) {
    const animation::Model model = import::load(models + "/glTF2/simple_skin/simple_skin.gltf");
    const std::vector<std::uint8_t> bytes = animation::to_bytes(model);
    expect_same_model(model, animation::model_from_bytes(bytes, "test"));
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        const std::string e = error_of([&] { return animation::model_from_bytes(std::span(bytes).first(n), "test"); });
        ASSERT_EQ(e.rfind("test: model data: ", 0), 0u) << "truncated to " << n << ": " << e;
    }
    for (std::size_t at = 0; at < bytes.size(); ++at) {
        std::vector<std::uint8_t> damaged = bytes;
        damaged[at] ^= 0x10;
        const std::string e = error_of([&] { return animation::model_from_bytes(damaged, "test"); });
        ASSERT_EQ(e.rfind("test: model data: ", 0), 0u) << "byte " << at << ": " << e;
    }
    std::vector<std::uint8_t> future = bytes;
    future[8] = std::uint8_t(animation::model_binary_version + 1);
    EXPECT_EQ(error_of([&] { return animation::model_from_bytes(future, "test"); }),
              "test: model data: version " + std::to_string(animation::model_binary_version + 1) +
                  ", this build reads " + std::to_string(animation::model_binary_version));
}

// The checksum is not the only guard: a payload that passes it (written by a buggy or hostile
// sender) is still checked against the model's invariants.
TEST(ModelBinary, InvariantsAreCheckedBehindAGoodChecksum) {
    animation::Model model = import::load(models + "/glTF2/simple_skin/simple_skin.gltf");
    model.meshes[0].indices[1] = 1000;
    EXPECT_EQ(error_of([&] { return animation::model_from_bytes(animation::to_bytes(model), "test"); }),
              "test: model data: mesh 0 index 1000 is past its 10 vertices");
    model = import::load(models + "/glTF2/simple_skin/simple_skin.gltf");
    model.meshes[0].joint_slots[0][0] = 7;
    EXPECT_EQ(error_of([&] { return animation::model_from_bytes(animation::to_bytes(model), "test"); }),
              "test: model data: mesh 0: palette slot 7 is past its 2 joints");
    model = import::load(models + "/glTF2/simple_skin/simple_skin.gltf");
    model.meshes[0].wide_influences = 5;
    model.meshes[0].wide_joint_slots.assign(5 * 10 - 1, 0);
    model.meshes[0].wide_weights.assign(5 * 10, 0.2f);
    EXPECT_EQ(error_of([&] { return animation::model_from_bytes(animation::to_bytes(model), "test"); }),
              "test: model data: mesh 0: wide influences 5 with 49 slots and 50 weights for 10 vertices");
    model.meshes[0].wide_joint_slots.assign(5 * 10, 0);
    model.meshes[0].wide_joint_slots[13] = 2;
    EXPECT_EQ(error_of([&] { return animation::model_from_bytes(animation::to_bytes(model), "test"); }),
              "test: model data: mesh 0: palette slot 2 is past its 2 joints");
    model.meshes[0].wide_joint_slots[13] = 1;
    EXPECT_NO_THROW(animation::model_from_bytes(animation::to_bytes(model), "test"));
}
