// The renderer's, the shadows' and the engine's public APIs on bad and edge-case input (what a
// review found): cameras and lights that give NaN, sizes GL refuses, empty and moved-from
// objects, a draw list with holes. Each is one sinew::Error line or a usable result, never a
// crash, a GL error or NaN cascades.
#include <sinew/animation/error.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/engine/texture.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/renderer/frame_renderer.hpp>
#include <sinew/shadows/cascade_report.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_map.hpp>
#include <sinew/shadows/shadow_map_view.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace {

using namespace sinew;
constexpr float inf = std::numeric_limits<float>::infinity();

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// A set is fine when it is empty (invalid input) or every number in its active cascades is finite.
::testing::AssertionResult usable(const shadows::CascadeSet& set) {
    if (set.count == 0) return ::testing::AssertionSuccess();
    for (int i = 0; i <= set.count; ++i)
        if (!std::isfinite(set.splits[std::size_t(i)]))
            return ::testing::AssertionFailure() << "split " << i << " is " << set.splits[std::size_t(i)];
    if (!finite(set.light_space)) return ::testing::AssertionFailure() << "light_space is not finite";
    const glm::vec3 d = set.light_direction;
    if (!(std::abs(glm::length(d) - 1.0f) < 1e-3f))
        return ::testing::AssertionFailure() << "light_direction (" << d.x << ", " << d.y << ", " << d.z
                                             << ") is not a unit vector";
    for (int i = 0; i < set.count; ++i) {
        const auto& c = set.cascades[std::size_t(i)];
        if (!finite(c.light_view_proj))
            return ::testing::AssertionFailure() << "cascade " << i << " light_view_proj is not finite (e.g. "
                                                 << c.light_view_proj[0][0] << ")";
        if (!std::isfinite(c.texel_world_size))
            return ::testing::AssertionFailure() << "cascade " << i << " texel_world_size " << c.texel_world_size;
    }
    return ::testing::AssertionSuccess();
}

shadows::CascadeCamera good_camera() {
    shadows::CascadeCamera c;
    c.view = glm::lookAt(glm::vec3(0, 2, 5), glm::vec3(0, 0, 0), glm::vec3(0, 1, 0));
    c.aspect = 1.6f;
    c.near_plane = 0.1f;
    c.far_plane = 50.0f;
    return c;
}
const glm::vec3 sun = glm::normalize(glm::vec3(-1.0f, -1.0f, -0.3f));

// ---- GL-free: cascade fitting and single-light matrices --------------------------------------

TEST(CascadeEdges, InfiniteFarPlaneIsRefusedOrFinite) {
    auto camera = good_camera();
    camera.far_plane = inf;
    const auto set = shadows::compute_cascades({}, camera, sun);
    EXPECT_TRUE(usable(set)) << "camera.validate() said '" << camera.validate() << "'";
}

TEST(CascadeEdges, InfiniteLightDirectionIsRefusedOrFinite) {
    const auto set = shadows::compute_cascades({}, good_camera(), glm::vec3(inf, -1.0f, 0.0f));
    EXPECT_TRUE(usable(set));
    // Finite but long (a position difference in a big world): glm::length overflows to inf.
    const auto long_set = shadows::compute_cascades({}, good_camera(), glm::vec3(1e20f, -1e20f, 0.0f));
    EXPECT_TRUE(usable(long_set));
}

TEST(CascadeEdges, CameraAtItsTargetIsRefusedOrFinite) {
    engine::Camera camera;
    camera.position = camera.target = {1.0f, 2.0f, 3.0f};  // a follow camera on top of its target
    const auto cascade_camera = shadows::cascade_camera(camera, 1.6f);
    const auto set = shadows::compute_cascades({}, cascade_camera, sun);
    EXPECT_TRUE(usable(set)) << "camera.validate() said '" << cascade_camera.validate() << "'";
}

TEST(CascadeEdges, InfiniteSceneBoundsAreRefusedOrFinite) {
    const animation::Aabb bounds{{-inf, -1.0f, -inf}, {inf, 1.0f, inf}};
    const auto set = shadows::compute_cascades({}, good_camera(), sun, bounds);
    EXPECT_TRUE(usable(set));
}

TEST(SingleLightEdges, SpotLightWithZeroDirectionIsFinite) {
    const auto m = shadows::spot_light({0, 5, 0}, glm::vec3(0.0f), 60.0f, 0.5f, 30.0f, 1024);
    EXPECT_TRUE(finite(m.view_proj)) << m.view_proj[0][0];
    EXPECT_TRUE(std::isfinite(m.direction.x)) << m.direction.x;
}

// No map has a resolution under 16 (check_resolution): the texel size divided by zero there.
TEST(SingleLightEdges, DirectionalLightWithAResolutionNoMapHasIsRefused) {
    const animation::Aabb bounds{{-1, -1, -1}, {1, 1, 1}};
    for (int resolution : {2, 1, 0, -5, 9000}) EXPECT_THROW(shadows::directional_light(sun, bounds, resolution), Error) << resolution;
    const auto m = shadows::directional_light(sun, bounds, 16);
    EXPECT_TRUE(finite(m.view_proj) && std::isfinite(m.texel_world_size));
    // Bounds that are not finite count as none.
    const auto unbounded = shadows::directional_light(sun, {{-inf, -1, -1}, {inf, 1, 1}}, 256);
    EXPECT_TRUE(finite(unbounded.view_proj) && std::isfinite(unbounded.texel_world_size));
}

TEST(CascadeReportEdges, SizesThatAreNotPositiveGiveEmptyImages) {
    const auto set = shadows::compute_cascades({}, good_camera(), sun);
    ASSERT_GT(set.count, 0);
    EXPECT_TRUE(shadows::cascade_diagram(set, good_camera(), -100, 100).empty());
    EXPECT_TRUE(shadows::cascade_diagram(set, good_camera(), 100, 0).empty());
    EXPECT_TRUE(shadows::cascade_top_view(set, good_camera(), sun, {}, -5).empty());
    EXPECT_TRUE(raster::Image(-3, 4).empty());
    EXPECT_TRUE(raster::Image(-3, 4).rgba.empty());
}

TEST(CascadeReportEdges, CameraAtItsTargetGivesAnEmptyReportNotACrash) {
    engine::Camera camera;
    camera.position = camera.target = {1.0f, 2.0f, 3.0f};
    shadows::CascadeReportInput input;
    input.camera = shadows::cascade_camera(camera, 1.6f);
    input.light_direction = sun;
    try {
        const auto report = shadows::cascade_report(input);
        EXPECT_TRUE(report.set.count == 0 || usable(report.set));
    } catch (const std::exception& e) {
        ADD_FAILURE() << typeid(e).name() << ": " << e.what();
    }
}

// ---- GL: engine and shadows objects ------------------------------------------------------------

class GlEdges : public ::testing::TestWithParam<engine::Api> {
protected:
    void SetUp() override {
        engine::ContextDesc desc;
        desc.api = GetParam();
        desc.log = [this](std::string_view line) { log_ += std::string(line) + "\n"; };
        context_ = platform::create_headless_context(desc);
    }
    int errors(const char* where) { return context_->check_errors(where); }
    std::unique_ptr<engine::Context> context_;
    std::string log_;
};

TEST_P(GlEdges, ShadowMapsImageWithBadCellSizeLeavesNoGlErrorAndRestoresCompareMode) {
    engine::ShaderLibrary shaders;
    renderer::FrameRenderer r(*context_, shaders, {.cascades = 2, .resolution = 256});
    for (int cell : {0, -8}) {
        SCOPED_TRACE("cell_size " + std::to_string(cell));
        try {
            (void)r.shadow_maps_image(cell);
            ADD_FAILURE() << "drew cells of " << cell << " pixels";
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        }
        glBindTexture(GL_TEXTURE_2D_ARRAY, r.shadow_maps()->texture());
        GLint mode = 0;
        glGetTexParameteriv(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, &mode);
        glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
        EXPECT_EQ(mode, GL_COMPARE_REF_TO_TEXTURE) << "the cascade array was left without depth compare";
    }
    EXPECT_EQ(errors("shadow_maps_image"), 0) << log_;
}

TEST_P(GlEdges, RenderTargetWithBadSizeIsOneClearErrorAndNoGlError) {
    for (const auto size : {glm::ivec2(0, 0), glm::ivec2(-1, 16), glm::ivec2(1 << 20, 4)}) {
        SCOPED_TRACE(std::to_string(size.x) + "x" + std::to_string(size.y));
        try {
            engine::RenderTarget target(size.x, size.y);
            ADD_FAILURE() << "accepted";
        } catch (const Error& e) {
            const std::string what = e.what();
            // GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT is 0x8CD6 (36054): "0x36054" is neither.
            EXPECT_EQ(what.find("0x36054"), std::string::npos) << what;
        }
        EXPECT_EQ(errors("RenderTarget"), 0) << log_;
        log_.clear();
    }
}

TEST_P(GlEdges, TextureFromBadImagesLeavesNoGlError) {
    engine::Image empty;  // 0x0
    { engine::Texture t(empty); }
    EXPECT_EQ(errors("0x0 texture"), 0) << log_;
    log_.clear();
    engine::Image negative;
    negative.width = -4;
    negative.height = 4;
    EXPECT_THROW(engine::Texture{negative}, Error);
    EXPECT_EQ(errors("negative texture"), 0) << log_;
    log_.clear();
}

// An Image whose fields disagree (the struct is public: width, height, rgba): glTexImage2D read
// width * height * 4 bytes from rgba.data(), past the end of the vector (under ASan a
// heap-buffer-overflow; without it the texture silently held heap garbage).
TEST_P(GlEdges, TextureFromInconsistentImageIsRefused) {
    engine::Image image;
    image.width = 256;
    image.height = 256;
    image.rgba.assign(16, 255);  // 4 pixels' worth
    EXPECT_THROW(engine::Texture(image, {.mipmaps = false}), Error);
    EXPECT_EQ(errors("inconsistent texture"), 0) << log_;
}

TEST_P(GlEdges, DrawingAMovedFromMeshIsNoGlErrorNorCrash) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const engine::Api api = GetParam();
    EXPECT_EXIT(
        {
            engine::ContextDesc desc;
            desc.api = api;
            auto context = platform::create_headless_context(desc);
            engine::Mesh cube = engine::upload(engine::make_cube());
            engine::Mesh other = std::move(cube);
            engine::RenderTarget target(16, 16);
            target.bind();
            engine::ShaderLibrary shaders;
            const auto program = engine::build_program(shaders, api, {"triangle.vert", "triangle.frag"});
            program.use();
            cube.draw();  // moved from: no vertex array (its count was still 36)
            std::exit(context->check_errors("moved-from draw") == 0 ? 0 : 3);
        },
        ::testing::ExitedWithCode(0), "");
}

TEST_P(GlEdges, UniformOfAnEmptyProgramIsNoGlError) {
    engine::ShaderLibrary shaders;
    engine::Program program = engine::build_program(shaders, GetParam(), {"triangle.vert", "triangle.frag"});
    engine::Program moved = std::move(program);
    EXPECT_EQ(program.uniform("uColor"), -1);
    const shadows::ShadowUniforms uniforms{program};  // what a game does with a moved-from member
    (void)uniforms;
    EXPECT_EQ(errors("uniform of moved-from program"), 0) << log_;
}

TEST_P(GlEdges, CompileErrorNamesTheErrorNotAnEarlierWarning) {
    const auto folder = std::filesystem::path(SINEW_TEST_OUT) / "gl_edges_warning_first";
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "w.vert") << "layout(location = 0) in vec3 aPos;\nvoid main() { gl_Position = vec4(aPos, 1.0); }\n";
    std::ofstream(folder / "w.frag") << "out vec4 fragColor;\n"
                                        "void main() {\n"
                                        "    float unset;\n"
                                        "    float a = unset * 2.0;\n"
                                        "    fragColor = vec4(a) + undeclared_thing;\n"
                                        "}\n";
    const engine::ShaderLibrary shaders(folder);
    try {
        (void)engine::build_program(shaders, GetParam(), {"w.vert", "w.frag"});
        ADD_FAILURE() << "compiled";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("undeclared_thing"), std::string::npos) << what;
        EXPECT_NE(what.find(":5:"), std::string::npos) << what;
    }
    EXPECT_EQ(errors("warning first"), 0) << log_;
}

// ---- GL: the frame renderer ------------------------------------------------------------------

struct Scene {
    engine::Mesh plane = engine::upload(engine::make_plane(8.0f));
    engine::Mesh cube = engine::upload(engine::make_cube());
    engine::RenderTarget target{64, 48};
    std::vector<renderer::StaticMesh> meshes;
    renderer::Frame frame;
    Scene() {
        meshes.push_back({&plane, {}, glm::mat4(1.0f), {{-8, 0, -8}, {8, 0, 8}}});
        meshes.push_back({&cube, {}, glm::translate(glm::mat4(1.0f), {0, 0.5f, 0}), {{-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f}}});
        frame.camera.position = {2.0f, 2.2f, 5.0f};
        frame.camera.target = {0.3f, 0.6f, 0.0f};
        frame.light.direction = sun;
        frame.width = 64;
        frame.height = 48;
        frame.meshes = meshes;
    }
};

// A draw list render() cannot draw is one sinew::Error, found before anything is drawn: the
// target keeps its clear colour.
TEST_P(GlEdges, RenderRefusesABadDrawListBeforeDrawing) {
    engine::ShaderLibrary shaders;
    Scene scene;
    const animation::Model hero = demo::make_character();
    const engine::SkinnedModel gpu(*context_, hero);
    const engine::ModelPalettes right = engine::make_palettes(hero);
    animation::Model other;
    other.source = "other";
    const engine::ModelPalettes wrong = engine::make_palettes(other);  // no meshes
    renderer::FrameRenderer r(*context_, shaders, {.cascades = 2, .resolution = 256});
    const auto refused = [&](const renderer::Frame& frame, const char* message) {
        scene.target.bind();
        glClearColor(1.0f, 0.0f, 1.0f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        try {
            r.render(frame);
            ADD_FAILURE() << "drew " << message;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
        const auto image = scene.target.read();
        for (std::size_t i = 0; i < image.rgba.size(); i += 4)
            if (image.rgba[i] != 255 || image.rgba[i + 1] != 0 || image.rgba[i + 2] != 255) {
                ADD_FAILURE() << "a pixel was drawn before the refusal: " << message;
                break;
            }
    };
    renderer::Frame frame = scene.frame;
    const renderer::Character wrong_palettes{&gpu, &wrong};
    frame.characters = {&wrong_palettes, 1};
    refused(frame, "palettes were made for another model");
    const renderer::Character no_model{nullptr, &right};
    frame.characters = {&no_model, 1};
    refused(frame, "character 0 has no model");
    const renderer::Character no_palettes{&gpu, nullptr};
    frame.characters = {&no_palettes, 1};
    refused(frame, "character 0 has no palettes");
    frame.characters = {};
    scene.meshes.push_back(renderer::StaticMesh{});  // mesh == nullptr, as default-made
    frame.meshes = scene.meshes;
    refused(frame, "static mesh 2 has no mesh");
    EXPECT_EQ(errors("bad draw lists"), 0) << log_;
}

TEST_P(GlEdges, RenderWithBadCamerasIsNoGlErrorAndNoNaNCascades) {
    engine::ShaderLibrary shaders;
    Scene scene;
    renderer::FrameRenderer r(*context_, shaders, {.cascades = 3, .resolution = 256});
    struct Case {
        const char* what;
        engine::Camera camera;
    };
    std::vector<Case> cases;
    auto base = scene.frame.camera;
    auto c = base;
    c.near_plane = 10.0f, c.far_plane = 1.0f;
    cases.push_back({"near > far", c});
    c = base;
    c.far_plane = inf;
    cases.push_back({"far inf", c});
    c = base;
    c.position = c.target;
    cases.push_back({"position == target", c});
    c = base;
    c.position = {std::nanf(""), 0, 0};
    cases.push_back({"NaN position", c});
    c = base;
    c.up = glm::normalize(c.target - c.position);
    cases.push_back({"up along the view", c});
    for (const Case& k : cases) {
        SCOPED_TRACE(k.what);
        scene.frame.camera = k.camera;
        scene.target.bind();
        EXPECT_NO_THROW(r.render(scene.frame));
        EXPECT_TRUE(usable(r.cascades()));
        EXPECT_EQ(errors(k.what), 0) << log_;
        log_.clear();
    }
}

TEST_P(GlEdges, RenderWithBadLightsIsNoGlErrorAndNoNaNCascades) {
    engine::ShaderLibrary shaders;
    Scene scene;
    renderer::FrameRenderer r(*context_, shaders, {.cascades = 3, .resolution = 256});
    for (const glm::vec3 d : {glm::vec3(0.0f), glm::vec3(0, -1, 0), glm::vec3(0, 1, 0), glm::vec3(std::nanf("")),
                              glm::vec3(inf, -1, 0), glm::vec3(1e20f, -1e20f, 0.0f)}) {
        SCOPED_TRACE(std::to_string(d.x) + "," + std::to_string(d.y) + "," + std::to_string(d.z));
        scene.frame.light.direction = d;
        scene.target.bind();
        EXPECT_NO_THROW(r.render(scene.frame));
        EXPECT_TRUE(usable(r.cascades()));
        EXPECT_EQ(errors("light"), 0) << log_;
        log_.clear();
    }
}

// The light direction (inf, -1, 0): the light space fell back to straight down, but the set's
// light_direction (the shader's uShadowLightDirection, the receiver culling's sweep) was NaN, so
// the frame was not the one the straight-down light space draws.
TEST_P(GlEdges, InfiniteLightDirectionDrawsTheFallbackLight) {
    engine::ShaderLibrary shaders;
    Scene scene;
    renderer::FrameRenderer r(*context_, shaders, {.cascades = 2, .resolution = 256});
    auto draw = [&](glm::vec3 d) {
        scene.frame.light.direction = d;
        scene.target.bind();
        r.render(scene.frame);
        return scene.target.read();
    };
    const auto fallback = draw({0, -1, 0});
    const auto broken = draw({inf, -1, 0});
    int differ = 0;
    for (std::size_t i = 0; i < fallback.rgba.size(); ++i) differ += fallback.rgba[i] != broken.rgba[i];
    EXPECT_EQ(differ, 0) << "channels that differ";
    EXPECT_EQ(errors("inf light"), 0) << log_;
}

TEST_P(GlEdges, TooLargeTextureIsOneErrorNotAGlError) {
    engine::Image image(1 << 15, 1);  // wider than llvmpipe's 16384
    EXPECT_THROW(engine::Texture{image}, Error);
    EXPECT_EQ(errors("too large texture"), 0) << log_;
}

// An empty map's framebuffer is 0, the game's: rendering into it would clear the game's depth.
TEST_P(GlEdges, RenderingIntoAnEmptyShadowMapIsRefused) {
    engine::RenderTarget target(16, 16);
    target.bind();
    const shadows::ShadowMap map;  // default: no texture, no framebuffer
    const auto light = shadows::directional_light(sun, {{-1, -1, -1}, {1, 1, 1}}, 256);
    EXPECT_THROW(map.render(light, {}, [](const shadows::LightMatrices&) {}), Error);
    EXPECT_EQ(errors("empty ShadowMap::render"), 0) << log_;
}

TEST_P(GlEdges, ShadowMapViewOfAnEmptyArrayIsASinewError) {
    engine::ShaderLibrary shaders;
    const shadows::ShadowMapView view(shaders, GetParam());
    const shadows::ShadowMapArray maps;  // default: 0 layers
    EXPECT_THROW((void)view.render(maps, 32), Error);
    EXPECT_EQ(errors("empty ShadowMapView"), 0) << log_;
}

// The largest settings validate() takes: 8 cascades of 8192^2 at 24 bits (2 GiB). Made, or
// refused with the reason; an allocation the GL refuses is a GL error by nature (the debug
// output logs it), so only a made array must leave none.
TEST_P(GlEdges, LargestValidShadowSettingsAreMadeOrSayTheyAreTooLarge) {
    engine::ShaderLibrary shaders;
    try {
        renderer::FrameRenderer r(*context_, shaders, {.cascades = 8, .resolution = 8192, .pcf_radius = 1});
        EXPECT_EQ(errors("largest settings"), 0) << log_;
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("8192x8192x8 (2048 MiB) is more than the GL can allocate"), std::string::npos)
            << e.what();
        EXPECT_EQ(log_.find("incomplete"), std::string::npos) << log_;
    }
}

INSTANTIATE_TEST_SUITE_P(Apis, GlEdges, ::testing::Values(engine::Api::gl33, engine::Api::gles30),
                         [](const auto& info) { return std::string(engine::api_name(info.param)); });

}  // namespace
