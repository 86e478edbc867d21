// The GL-free parts of the engine and the shader library's include expansion (no GL context:
// these run under LeakSanitizer too).
#include <sinew/animation/error.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/engine/transform.hpp>
#include <sinew/tooling/image_compare.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

using namespace sinew;

// The tiles of a plane draw the plane: one tile is make_plane itself, and every tile's corners
// carry the plane's own position-to-UV mapping, meeting their neighbours' corners exactly.
TEST(Geometry, PlaneTilesAreThePlaneCutApart) {
    const engine::MeshData plane = engine::make_plane(3.0f, 2.0f);
    const engine::MeshData one = engine::make_plane_tile(3.0f, 2.0f, {1, 1}, {0, 0});
    ASSERT_EQ(one.vertices.size(), plane.vertices.size());
    EXPECT_EQ(one.indices, plane.indices);
    for (std::size_t i = 0; i < plane.vertices.size(); ++i) {
        EXPECT_EQ(one.vertices[i].position, plane.vertices[i].position);
        EXPECT_EQ(one.vertices[i].uv, plane.vertices[i].uv);
        EXPECT_EQ(one.vertices[i].normal, plane.vertices[i].normal);
    }
    // The plane's UV at a position: u from -X, v from +Z, uv_repeat across.
    const auto uv_at = [](glm::vec3 p) { return glm::vec2((p.x + 3.0f) / 6.0f * 2.0f, (3.0f - p.z) / 6.0f * 2.0f); };
    const glm::ivec2 tiles(3, 2);
    float area = 0.0f;
    for (int z = 0; z < tiles.y; ++z)
        for (int x = 0; x < tiles.x; ++x) {
            const engine::MeshData t = engine::make_plane_tile(3.0f, 2.0f, tiles, {x, z});
            ASSERT_EQ(t.vertices.size(), 4u);
            for (const auto& v : t.vertices) {
                EXPECT_NEAR(v.uv.x, uv_at(v.position).x, 1e-6f);
                EXPECT_NEAR(v.uv.y, uv_at(v.position).y, 1e-6f);
                EXPECT_EQ(v.position.y, 0.0f);
            }
            // The right neighbour starts where this one ends, to the bit.
            if (x + 1 < tiles.x) {
                const engine::MeshData n = engine::make_plane_tile(3.0f, 2.0f, tiles, {x + 1, z});
                EXPECT_EQ(t.vertices[1].position, n.vertices[0].position);
                EXPECT_EQ(t.vertices[1].uv, n.vertices[0].uv);
            }
            const glm::vec3 a = t.vertices[0].position, c = t.vertices[2].position;
            area += std::abs((c.x - a.x) * (c.z - a.z));
        }
    EXPECT_NEAR(area, 36.0f, 1e-4f) << "the tiles cover the 6 x 6 plane";
}

TEST(TransformTree, WorldIsParentTimesLocalInOnePass) {
    engine::TransformTree tree;
    const int root = tree.add(engine::TransformTree::no_parent);
    const int child = tree.add(root);
    tree.local(root).translation = {1, 0, 0};
    tree.local(root).rotation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
    tree.local(child).translation = {0, 0, 2};
    tree.update();
    const glm::vec3 p = tree.world(child)[3];
    // (0, 0, 2) turned a quarter about +Y is (2, 0, 0), then moved by (1, 0, 0).
    EXPECT_NEAR(p.x, 3.0f, 1e-6f);
    EXPECT_NEAR(p.y, 0.0f, 1e-6f);
    EXPECT_NEAR(p.z, 0.0f, 1e-6f);
    EXPECT_THROW(tree.add(7), Error);
}

TEST(Camera, OrbitLooksAtItsTargetFromItsDistance) {
    engine::OrbitCamera orbit;
    orbit.target = {1, 2, 3};
    orbit.distance = 4;
    orbit.yaw_degrees = 30;
    orbit.pitch_degrees = 100;  // kept below the pole
    orbit.rotate(0, 0);
    EXPECT_LT(orbit.pitch_degrees, 89.01f);
    EXPECT_NEAR(glm::length(orbit.position() - orbit.target), 4.0f, 1e-5f);
    const auto camera = orbit.camera();
    const glm::vec4 target_in_view = camera.view() * glm::vec4(orbit.target, 1.0f);
    EXPECT_NEAR(target_in_view.x, 0.0f, 1e-4f);
    EXPECT_NEAR(target_in_view.y, 0.0f, 1e-4f);
    EXPECT_NEAR(target_in_view.z, -4.0f, 1e-4f);
}

TEST(Api, ParsesTheTwoNamesOnly) {
    EXPECT_EQ(engine::parse_api("gl33"), engine::Api::gl33);
    EXPECT_EQ(engine::parse_api("gles30"), engine::Api::gles30);
    EXPECT_THROW(engine::parse_api("gl46"), Error);
}

TEST(ShaderLibrary, ExpandsIncludesWithLineDirectivesPerFile) {
    const auto folder = std::filesystem::path(SINEW_TEST_OUT) / "shader_library";
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "main.frag") << "// one\n#include \"chunk.glsl\"\nvoid main() {}\n";
    std::ofstream(folder / "chunk.glsl") << "float chunk() { return 1.0; }\n";
    const engine::ShaderLibrary library(folder);
    const auto gles = library.expand(engine::Api::gles30, "main.frag", "#define X 1");
    EXPECT_EQ(gles.text.rfind("#version 300 es\n", 0), 0u);
    EXPECT_NE(gles.text.find("#define X 1\n"), std::string::npos);
    ASSERT_EQ(gles.files.size(), 2u);
    EXPECT_EQ(gles.files[1], (folder / "chunk.glsl").string());
    // main.frag is source string 0, the chunk 1, and main resumes at its line 3.
    EXPECT_NE(gles.text.find("#line 1 1\nfloat chunk()"), std::string::npos);
    EXPECT_NE(gles.text.find("#line 3 0\nvoid main()"), std::string::npos);
    EXPECT_EQ(library.expand(engine::Api::gl33, "main.frag").text.rfind("#version 330 core\n", 0), 0u);
    EXPECT_THROW(library.expand(engine::Api::gl33, "missing.frag"), Error);
    // The embedded library has the project's shaders.
    EXPECT_NO_THROW(engine::ShaderLibrary().source("skinning.glsl"));
}

TEST(ShaderLibrary, IncludeCycleIsAnError) {
    const auto folder = std::filesystem::path(SINEW_TEST_OUT) / "shader_cycle";
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "a.glsl") << "#include \"b.glsl\"\n";
    std::ofstream(folder / "b.glsl") << "#include \"a.glsl\"\n";
    EXPECT_THROW(engine::ShaderLibrary(folder).expand(engine::Api::gl33, "a.glsl"), Error);
}

TEST(Image, SavesAndLoadsStraightAlphaExactly) {
    raster::Image image(3, 2);
    for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = std::uint8_t(i * 37 % 256);
    image.rgba[3] = 128;  // half-transparent: must not be premultiplied on the way
    const auto path = std::filesystem::path(SINEW_TEST_OUT) / "image_round_trip.png";
    engine::save_image(image, path);
    const auto back = engine::load_image(path);
    EXPECT_EQ(back.width, 3);
    EXPECT_EQ(back.rgba, image.rgba);
    const auto c = tooling::compare_images(back, image, tooling::CompareThresholds{});
    EXPECT_EQ(c.failing_pixels, 0u);
    EXPECT_THROW(engine::load_image("/nonexistent.png"), Error);
    EXPECT_THROW(engine::save_image(image, "/nonexistent/folder/x.png"), Error);
    EXPECT_FALSE(std::filesystem::exists("/nonexistent/folder/x.png.partial.png"));
}

TEST(Context, AdoptingWithoutACurrentContextIsAnError) {
    EXPECT_THROW(engine::adopt_current_context({}), Error);
}

}  // namespace
