// glTF animation samplers as the file writes them (DESIGN.md: STEP holds the last key,
// CUBICSPLINE is glTF's Hermite with its tangents scaled by the key interval, rotations
// normalised after). The tests write their own files, a text glTF with a base64 buffer and the
// same as GLB, with known keys, and check poses between keys against the formulas written out
// here; Assimp 5.2.5 alone would play the step track as linear and drop the cubic tangents.
#include <sinew/animation/error.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/import/load.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

using namespace sinew;
using json = nlohmann::json;

namespace {

const std::string models = SINEW_ASSIMP_MODELS;

std::string out_dir() {
    std::filesystem::create_directories(std::string(SINEW_TEST_OUT) + "/gltf");
    return std::string(SINEW_TEST_OUT) + "/gltf";
}

// Keys at uneven intervals (1 s, then 2 s) so a tangent that is not scaled by its interval
// shows.
const std::vector<float> times{0.0f, 1.0f, 3.0f};
const std::vector<glm::vec3> step_translations{{0, 0, 0}, {1, 2, 3}, {4, 5, 6}};
const glm::quat z90 = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
const glm::quat z180 = glm::angleAxis(glm::radians(180.0f), glm::vec3(0, 0, 1));
const std::vector<glm::quat> linear_rotations{glm::quat(1, 0, 0, 0), z90, z180};
// in-tangent, value, out-tangent per key
const std::vector<glm::vec3> cubic_translations{{0, 0, 0}, {0, 0, 0}, {1, 0, 0},    //
                                                {2, 0, 0}, {1, 1, 0}, {0, 1, 0},    //
                                                {0, 0, 1}, {2, 0, 2}, {0, 0, 0}};
const glm::quat x60 = glm::angleAxis(glm::radians(60.0f), glm::vec3(1, 0, 0));
const std::vector<glm::quat> cubic_rotations{glm::quat(0, 0, 0, 0), glm::quat(1, 0, 0, 0), glm::quat(0, 0.5f, 0, 0),
                                             glm::quat(0, 0.3f, 0, 0), x60, glm::quat(0, 0, 0.2f, 0),
                                             glm::quat(0, 0, 0, 0), z90, glm::quat(0, 0, 0, 0)};

template <class T>
void append(std::vector<std::uint8_t>& bytes, const std::vector<T>& values) {
    const std::size_t at = bytes.size();
    bytes.resize(at + values.size() * sizeof(T));
    std::memcpy(bytes.data() + at, values.data(), values.size() * sizeof(T));
}

std::vector<float> xyzw(const std::vector<glm::quat>& qs) {
    std::vector<float> out;
    for (const glm::quat& q : qs) out.insert(out.end(), {q.x, q.y, q.z, q.w});
    return out;
}

std::string base64(const std::vector<std::uint8_t>& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t v = std::uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= std::uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= bytes[i + 2];
        out += digits[(v >> 18) & 63];
        out += digits[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? digits[v & 63] : '=';
    }
    return out;
}

// Four nodes, each with the one-triangle mesh (so each is a joint), under one root; node 1
// steps its translation, node 2 turns linearly, node 3 moves and turns by cubic splines. The
// buffer is returned, the JSON refers to it as buffer 0 without a uri.
json scene(std::vector<std::uint8_t>& buffer) {
    buffer.clear();
    struct View {
        std::size_t offset, length;
    };
    std::vector<View> views;
    auto add = [&](auto values) {
        const std::size_t at = buffer.size();
        append(buffer, values);
        views.push_back({at, buffer.size() - at});
    };
    add(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});  // 0: triangle positions
    add(times);                                          // 1
    add(step_translations);                              // 2
    add(xyzw(linear_rotations));                         // 3
    add(cubic_translations);                             // 4
    add(xyzw(cubic_rotations));                          // 5
    json j;
    j["asset"] = {{"version", "2.0"}};
    j["scene"] = 0;
    j["scenes"] = json::array({{{"nodes", {0}}}});
    j["nodes"] = json::array({{{"name", "root"}, {"children", {1, 2, 3}}},
                              {{"name", "stepper"}, {"mesh", 0}, {"translation", {9, 9, 9}}},
                              {{"name", "turner"}, {"mesh", 0}},
                              {{"name", "spline"}, {"mesh", 0}}});
    j["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", 0}}}}})}}});
    json accessors = json::array();
    accessors.push_back({{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
                         {"min", {0, 0, 0}}, {"max", {1, 1, 0}}});
    accessors.push_back({{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "SCALAR"},
                         {"min", {0}}, {"max", {3}}});
    accessors.push_back({{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
    accessors.push_back({{"bufferView", 3}, {"componentType", 5126}, {"count", 3}, {"type", "VEC4"}});
    accessors.push_back({{"bufferView", 4}, {"componentType", 5126}, {"count", 9}, {"type", "VEC3"}});
    accessors.push_back({{"bufferView", 5}, {"componentType", 5126}, {"count", 9}, {"type", "VEC4"}});
    j["accessors"] = accessors;
    json buffer_views = json::array();
    for (const View& v : views) buffer_views.push_back({{"buffer", 0}, {"byteOffset", v.offset}, {"byteLength", v.length}});
    j["bufferViews"] = buffer_views;
    j["buffers"] = json::array({{{"byteLength", buffer.size()}}});
    j["animations"] = json::array({{
        {"name", "keys"},
        {"samplers", json::array({{{"input", 1}, {"output", 2}, {"interpolation", "STEP"}},
                                  {{"input", 1}, {"output", 3}},  // LINEAR by default
                                  {{"input", 1}, {"output", 4}, {"interpolation", "CUBICSPLINE"}},
                                  {{"input", 1}, {"output", 5}, {"interpolation", "CUBICSPLINE"}}})},
        {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}},
                                  {{"sampler", 1}, {"target", {{"node", 2}, {"path", "rotation"}}}},
                                  {{"sampler", 2}, {"target", {{"node", 3}, {"path", "translation"}}}},
                                  {{"sampler", 3}, {"target", {{"node", 3}, {"path", "rotation"}}}}})},
    }});
    return j;
}

std::string write_gltf(const std::string& name, const std::function<void(json&)>& edit = {}) {
    std::vector<std::uint8_t> buffer;
    json j = scene(buffer);
    j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(buffer);
    if (edit) edit(j);
    const std::string path = out_dir() + "/" + name + ".gltf";
    std::ofstream(path) << j.dump(1);
    return path;
}

std::string write_glb(const std::string& name) {
    std::vector<std::uint8_t> buffer;
    std::string text = scene(buffer).dump();
    while (text.size() % 4) text += ' ';
    while (buffer.size() % 4) buffer.push_back(0);
    auto u32 = [](std::vector<std::uint8_t>& out, std::uint32_t v) {
        for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
    };
    std::vector<std::uint8_t> file;
    u32(file, 0x46546C67u);
    u32(file, 2);
    u32(file, std::uint32_t(12 + 8 + text.size() + 8 + buffer.size()));
    u32(file, std::uint32_t(text.size()));
    u32(file, 0x4E4F534Au);
    file.insert(file.end(), text.begin(), text.end());
    u32(file, std::uint32_t(buffer.size()));
    u32(file, 0x004E4942u);
    file.insert(file.end(), buffer.begin(), buffer.end());
    const std::string path = out_dir() + "/" + name + ".glb";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(file.data()), std::streamsize(file.size()));
    return path;
}

// ---- The formulas, written out from the glTF 2.0 specification (Appendix C). ----

// Key k and s in [0, 1) for time t inside the keys.
std::pair<std::size_t, float> segment(float t) {
    std::size_t k = t < times[1] ? 0 : 1;
    return {k, (t - times[k]) / (times[k + 1] - times[k])};
}

template <class V>
V hermite(const std::vector<V>& keys, float t) {
    auto [k, s] = segment(t);
    const float dt = times[k + 1] - times[k];
    const V& v0 = keys[3 * k + 1];
    const V& b0 = keys[3 * k + 2];
    const V& a1 = keys[3 * (k + 1)];
    const V& v1 = keys[3 * (k + 1) + 1];
    const float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * dt * b0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * dt * a1;
}

glm::quat reference_slerp(glm::quat a, glm::quat b, float s) {
    double d = double(a.w) * b.w + double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z;
    if (d < 0) {
        b = -b;
        d = -d;
    }
    const double angle = std::acos(std::min(d, 1.0));
    const double wa = std::sin((1 - s) * angle) / std::sin(angle), wb = std::sin(s * angle) / std::sin(angle);
    return glm::quat(float(wa * a.w + wb * b.w), float(wa * a.x + wb * b.x), float(wa * a.y + wb * b.y),
                     float(wa * a.z + wb * b.z));
}

struct Sampled {
    animation::Transform stepper, turner, spline;
};

Sampled sample(const animation::Model& model, float t) {
    const animation::Clip& clip = model.clips.at(0);
    animation::SamplingContext context(clip);
    animation::Pose pose(model.skeleton.size());
    animation::SamplingJob job{&clip, t, animation::Wrap::clamp, &context, model.skeleton.rest(), pose.joints};
    EXPECT_TRUE(job.run());
    auto joint = [&](const char* name) {
        const std::int32_t j = model.skeleton.find(name);
        EXPECT_GE(j, 0) << name;
        return pose.joints.at(std::size_t(j));
    };
    return {joint("stepper"), joint("turner"), joint("spline")};
}

void expect_near(const glm::vec3& a, const glm::vec3& b, float tolerance, const std::string& what) {
    EXPECT_LT(glm::length(a - b), tolerance) << what << ": got (" << a.x << ", " << a.y << ", " << a.z << "), want ("
                                             << b.x << ", " << b.y << ", " << b.z << ")";
}

void expect_same_rotation(const glm::quat& a, const glm::quat& b, float tolerance, const std::string& what) {
    const float d = std::abs(glm::dot(a, b));
    EXPECT_GT(d, 1.0f - tolerance) << what << ": got (" << a.w << ", " << a.x << ", " << a.y << ", " << a.z
                                   << "), want (" << b.w << ", " << b.x << ", " << b.y << ", " << b.z << ")";
}

void check_keys_as_written(const std::string& path) {
    SCOPED_TRACE(path);
    const animation::Model model = import::load(path);
    ASSERT_EQ(model.clips.size(), 1u);
    EXPECT_EQ(model.clips[0].name(), "keys");
    EXPECT_FLOAT_EQ(model.clips[0].duration(), 3.0f);
    for (float t : {0.0f, 0.25f, 0.5f, 0.999f, 1.0f, 1.5f, 2.0f, 2.75f, 3.0f}) {
        const std::string at = "t = " + std::to_string(t);
        const Sampled got = sample(model, t);
        // STEP: the last key at or before t.
        const std::size_t last = t < 1.0f ? 0 : t < 3.0f ? 1 : 2;
        expect_near(got.stepper.translation, step_translations[last], 1e-6f, "step translation, " + at);
        // A channel that lacks a component keeps the node's stored one.
        expect_near(got.stepper.scale, glm::vec3(1), 1e-6f, "step node scale, " + at);
        if (t >= 3.0f) continue;  // the rest are clamped at the last key, checked below
        auto [k, s] = segment(t);
        expect_same_rotation(got.turner.rotation, reference_slerp(linear_rotations[k], linear_rotations[k + 1], s), 1e-6f,
                             "linear rotation, " + at);
        expect_near(got.spline.translation, hermite(cubic_translations, t), 1e-5f, "cubic translation, " + at);
        expect_same_rotation(got.spline.rotation, glm::normalize(hermite(cubic_rotations, t)), 1e-6f,
                             "cubic rotation, " + at);
        EXPECT_NEAR(glm::length(got.spline.rotation), 1.0f, 1e-6f) << "cubic rotation normalised, " << at;
    }
    const Sampled end = sample(model, 3.0f);
    expect_near(end.spline.translation, cubic_translations[7], 1e-6f, "cubic translation at the last key");
    expect_same_rotation(end.spline.rotation, z90, 1e-6f, "cubic rotation at the last key");
}

}  // namespace

TEST(ImportGltf, TextFileWithBase64BufferKeepsStepLinearAndCubicKeys) { check_keys_as_written(write_gltf("keys")); }

TEST(ImportGltf, BinaryFileKeepsStepLinearAndCubicKeys) { check_keys_as_written(write_glb("keys")); }

// Hand values where the formula is easy to do on paper: the cubic translation at t = 2 is in
// the second interval (dt = 2, s = 0.5): 0.5 v1 + 0.125 * 2 * b1 + 0.5 v2 - 0.125 * 2 * a2.
TEST(ImportGltf, CubicTangentsAreScaledByTheKeyInterval) {
    const animation::Model model = import::load(write_gltf("hand"));
    const glm::vec3 want = 0.5f * glm::vec3(1, 1, 0) + 0.25f * glm::vec3(0, 1, 0) + 0.5f * glm::vec3(2, 0, 2) -
                           0.25f * glm::vec3(0, 0, 1);
    expect_near(sample(model, 2.0f).spline.translation, want, 1e-6f, "cubic translation at t = 2");
    EXPECT_NEAR(want.y, 0.75f, 1e-7f);
    // Linear between the keys would give (1.5, 0.5, 1); Assimp 5.2.5 plays the keys so.
    EXPECT_GT(glm::length(sample(model, 2.0f).spline.translation - glm::vec3(1.5f, 0.5f, 1.0f)), 0.2f);
}

TEST(ImportGltf, TheClipsTracksSayTheirInterpolation) {
    const animation::Model model = import::load(write_gltf("tracks"));
    const animation::Clip& clip = model.clips.at(0);
    auto joint = [&](const char* name) { return std::size_t(model.skeleton.find(name)); };
    EXPECT_EQ(clip.translation(joint("stepper")).interpolation, animation::Interpolation::step);
    EXPECT_EQ(clip.rotation(joint("turner")).interpolation, animation::Interpolation::linear);
    EXPECT_EQ(clip.translation(joint("spline")).interpolation, animation::Interpolation::cubic);
    EXPECT_EQ(clip.rotation(joint("spline")).interpolation, animation::Interpolation::cubic);
    EXPECT_EQ(clip.translation(joint("spline")).values.size(), 9u);
    EXPECT_EQ(clip.translation(joint("turner")).size(), 0u);  // no channel: the node's own
}

namespace {
std::string error_of(const std::string& path) {
    try {
        (void)import::load(path);
    } catch (const Error& e) {
        return e.what();
    }
    return "(loaded)";
}
}  // namespace

TEST(ImportGltf, AnOutputShortOfItsKeysIsRefusedNamingTheSampler) {
    // Six cubic outputs for three keys: the importer must not read past them.
    const std::string path = write_gltf("short", [](json& j) { j["accessors"][4]["count"] = 6; });
    EXPECT_EQ(error_of(path), "import: " + path + ": animation 0 sampler 2: 6 outputs for 3 CUBICSPLINE keys (3 per key)");
}

TEST(ImportGltf, AnAccessorPastItsBufferViewIsRefused) {
    const std::string path = write_gltf("past", [](json& j) { j["accessors"][2]["byteOffset"] = 16; });
    EXPECT_EQ(error_of(path), "import: " + path +
                                  ": animation 0 sampler 0 output: accessor 2 needs 36 bytes from offset 16 of a "
                                  "bufferView of 36");
}

TEST(ImportGltf, AnUnknownInterpolationIsRefused) {
    const std::string path = write_gltf("unknown", [](json& j) { j["animations"][0]["samplers"][1]["interpolation"] = "SMOOTH"; });
    EXPECT_EQ(error_of(path), "import: " + path + ": animation 0 sampler 1: interpolation 'SMOOTH' is not LINEAR, STEP or CUBICSPLINE");
}

TEST(ImportGltf, UnsortedKeysAreSortedWithTheirTangents) {
    // Times 3, 0, 1 with the cubic keys moved along: the same curve after sorting.
    const std::string path = write_gltf("unsorted", [](json& j) {
        std::vector<std::uint8_t> buffer;
        (void)scene(buffer);
        std::vector<float> t{3, 0, 1};
        std::vector<glm::vec3> step{step_translations[2], step_translations[0], step_translations[1]};
        std::vector<glm::vec3> cubic(cubic_translations.begin() + 6, cubic_translations.end());
        cubic.insert(cubic.end(), cubic_translations.begin(), cubic_translations.begin() + 6);
        std::vector<std::uint8_t> extra;
        append(extra, t);
        append(extra, step);
        append(extra, cubic);
        const std::size_t at = buffer.size();
        buffer.insert(buffer.end(), extra.begin(), extra.end());
        j["buffers"][0] = {{"byteLength", buffer.size()}, {"uri", "data:application/gltf-buffer;base64," + base64(buffer)}};
        j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", extra.size()}});
        const std::size_t view = j["bufferViews"].size() - 1;
        j["accessors"].push_back({{"bufferView", view}, {"componentType", 5126}, {"count", 3}, {"type", "SCALAR"}});
        j["accessors"].push_back({{"bufferView", view}, {"byteOffset", 12}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
        j["accessors"].push_back({{"bufferView", view}, {"byteOffset", 48}, {"componentType", 5126}, {"count", 9}, {"type", "VEC3"}});
        const std::size_t first = j["accessors"].size() - 3;
        j["animations"][0]["samplers"][0] = {{"input", first}, {"output", first + 1}, {"interpolation", "STEP"}};
        j["animations"][0]["samplers"][2] = {{"input", first}, {"output", first + 2}, {"interpolation", "CUBICSPLINE"}};
    });
    const animation::Model model = import::load(path);
    ASSERT_FALSE(model.warnings.empty());
    EXPECT_NE(model.warnings[0].find("key times were not sorted; sorted them"), std::string::npos) << model.warnings[0];
    for (float t : {0.5f, 2.0f}) {
        const Sampled got = sample(model, t);
        expect_near(got.stepper.translation, step_translations[t < 1 ? 0 : 1], 1e-6f, "step after sorting");
        expect_near(got.spline.translation, hermite(cubic_translations, t), 1e-5f, "cubic after sorting");
    }
    import::Options strict;
    strict.refuse_unsorted_keys = true;
    try {
        (void)import::load(path, strict);
        ADD_FAILURE() << "loaded";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("key times are not sorted"), std::string::npos) << e.what();
    }
}

// Files Assimp reads on its own still import: the skinned glTF of assimp-testmodels (linear
// keys) and the morph cube (its "weights" channel is not a joint's and is left out).
TEST(ImportGltf, AssimpTestModelsStillImport) {
    const animation::Model skin = import::load(models + "/glTF2/simple_skin/simple_skin.gltf");
    ASSERT_EQ(skin.clips.size(), 1u);
    EXPECT_GT(skin.clips[0].key_count(animation::Channel::rotation), 0u);
    for (std::size_t j = 0; j < skin.skeleton.size(); ++j)
        EXPECT_EQ(skin.clips[0].rotation(j).interpolation, animation::Interpolation::linear);
    const std::string morph = models + "/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf";
    const animation::Model cube = import::load(morph);
    EXPECT_EQ(cube.meshes.size(), 1u);
    for (const std::string& w : cube.warnings) EXPECT_EQ(w.find("differs from Assimp"), std::string::npos) << w;
}

// The buffer in a file beside the glTF (Assimp 5.2.5 does not percent-decode uris, so a plain
// name); and a sparse accessor that
// replaces the step track's middle key.
TEST(ImportGltf, ExternalBufferAndSparseAccessor) {
    std::vector<std::uint8_t> buffer;
    json j = scene(buffer);
    const std::size_t at = buffer.size();
    append(buffer, std::vector<std::uint32_t>{1});
    append(buffer, std::vector<glm::vec3>{{7, 8, 9}});
    j["buffers"][0] = {{"byteLength", buffer.size()}, {"uri", "keys_data.bin"}};
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 4}});
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at + 4}, {"byteLength", 12}});
    const std::size_t views = j["bufferViews"].size();
    j["accessors"][2]["sparse"] = {{"count", 1},
                                   {"indices", {{"bufferView", views - 2}, {"componentType", 5125}}},
                                   {"values", {{"bufferView", views - 1}}}};
    std::ofstream(out_dir() + "/keys_data.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(buffer.data()), std::streamsize(buffer.size()));
    const std::string path = out_dir() + "/external.gltf";
    std::ofstream(path) << j.dump(1);
    const animation::Model model = import::load(path);
    expect_near(sample(model, 0.5f).stepper.translation, step_translations[0], 1e-6f, "key 0 as written");
    expect_near(sample(model, 1.5f).stepper.translation, glm::vec3(7, 8, 9), 1e-6f, "key 1 from the sparse values");
    expect_near(sample(model, 3.0f).stepper.translation, step_translations[2], 1e-6f, "key 2 as written");
    expect_near(sample(model, 2.0f).spline.translation, hermite(cubic_translations, 2.0f), 1e-5f, "cubic from the file");
}
