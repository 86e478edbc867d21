// A second opinion on the GPU frame: the demo character's silhouette drawn by GL (palette
// skinning in the vertex stage, one flat colour) and by the software rasterizer (CPU skinning
// through pose_model, mask mode), with the same view-projection, overlaps with IoU >= 0.98.
// Both sample coverage at pixel centres, so they differ only where an edge passes within
// float rounding of a centre: a few pixels along the outline, far under 2% of the area. A
// wrong pose, camera, winding or clip shows as a whole limb out of place, well over it.
#include <sinew/animation/animator.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/raster/raster.hpp>
#include <sinew/tooling/silhouette.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace {

using namespace sinew;
namespace fs = std::filesystem;

constexpr int width = 240, height = 320;

struct Moment {
    const char* clip;
    float seconds;
};
// Mid-stride, the other stride, and the arm raised: three different outlines.
constexpr Moment moments[] = {{"walk", 0.0f}, {"walk", 0.37f}, {"wave", 0.8f}};

bool drawn(raster::Color c) { return c.r > 127; }

// Grey where both drew, red where only the GPU did, green where only the software rasterizer.
raster::Image overlay(const raster::Image& gpu, const raster::Image& cpu) {
    raster::Image out(gpu.width, gpu.height);
    for (int y = 0; y < gpu.height; ++y)
        for (int x = 0; x < gpu.width; ++x) {
            const bool g = drawn(raster::get_pixel(gpu, x, y)), c = drawn(raster::get_pixel(cpu, x, y));
            raster::set_pixel(out, x, y,
                              g && c ? raster::Color{110, 110, 110, 255}
                              : g    ? raster::Color{255, 40, 40, 255}
                              : c    ? raster::Color{40, 255, 40, 255}
                                     : raster::Color{0, 0, 0, 255});
        }
    return out;
}

// Drawn pixels on the image border: the character must be framed whole.
int border_pixels(const raster::Image& image) {
    int n = 0;
    for (int x = 0; x < image.width; ++x) n += drawn(raster::get_pixel(image, x, 0)) + drawn(raster::get_pixel(image, x, image.height - 1));
    for (int y = 0; y < image.height; ++y) n += drawn(raster::get_pixel(image, 0, y)) + drawn(raster::get_pixel(image, image.width - 1, y));
    return n;
}

class Silhouette : public ::testing::TestWithParam<std::string> {};

TEST_P(Silhouette, GpuFrameMatchesSoftwareRasterizer) {
    const std::string& api_name = GetParam();
    const engine::Api api = engine::parse_api(api_name);
    engine::ContextDesc desc;
    desc.api = api;
    auto context = platform::create_headless_context(desc);
    const engine::ShaderLibrary shaders;
    const animation::Model model = demo::make_character();
    const engine::SkinnedModel gpu(*context, model);
    const engine::Program flat = engine::build_program(
        shaders, api, {"skinned.vert", "color.frag", gpu.skinning_defines()});
    auto palettes = engine::make_palettes(model);
    animation::Animator animator(model);
    engine::RenderTarget target(width, height);
    raster::RasterTarget software(width, height);

    // The character is 1.8 tall on y = 0, facing +Z; seen from the front right, a little above.
    engine::Camera camera;
    camera.position = {1.1f, 1.3f, 3.0f};
    camera.target = {0.0f, 0.95f, 0.0f};
    camera.fov_y_degrees = 40.0f;
    camera.near_plane = 0.5f;
    camera.far_plane = 20.0f;
    const glm::mat4 view = camera.view(), projection = camera.projection(float(width) / float(height));

    const fs::path out = fs::path(SINEW_TEST_OUT) / "silhouette";
    fs::create_directories(out);

    for (const Moment& moment : moments) {
        const int clip = model.find_clip(moment.clip);
        ASSERT_GE(clip, 0) << moment.clip;
        char label[64];
        std::snprintf(label, sizeof label, "%s_%s_%.2f", api_name.c_str(), moment.clip, double(moment.seconds));

        animation::AnimatorInput input;
        input.base = {clip, moment.seconds, animation::Wrap::loop};
        animator.update(input);
        engine::compute_palettes(model, animator.models(), palettes);
        target.bind();
        glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_CULL_FACE);
        glDisable(GL_BLEND);
        flat.use();
        glUniformMatrix4fv(flat.uniform("uView"), 1, GL_FALSE, glm::value_ptr(view));
        glUniformMatrix4fv(flat.uniform("uProjection"), 1, GL_FALSE, glm::value_ptr(projection));
        glUniform4f(flat.uniform("uColor"), 1.0f, 1.0f, 1.0f, 1.0f);
        gpu.draw_with(engine::SkinningUniforms(flat), palettes, glm::mat4(1.0f));
        const raster::Image gpu_image = target.read();
        context->check_errors(std::string("silhouette ") + label);

        // The character is closed: with its back faces culled (what the depth pass asks for)
        // the silhouette is the same, and culling is left off.
        ASSERT_TRUE(gpu.closed(0));
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glCullFace(GL_FRONT);
        gpu.draw_with(engine::SkinningUniforms(flat), palettes, glm::mat4(1.0f), true);
        const raster::Image culled = target.read();
        GLint cull_mode = 0;
        glGetIntegerv(GL_CULL_FACE_MODE, &cull_mode);
        EXPECT_EQ(cull_mode, GL_BACK);
        EXPECT_FALSE(glIsEnabled(GL_CULL_FACE));
        std::size_t silhouette = 0, changed = 0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const bool a = drawn(raster::get_pixel(gpu_image, x, y)), b = drawn(raster::get_pixel(culled, x, y));
                silhouette += a;
                changed += a != b;
            }
        std::printf("silhouette %s: back faces culled, %zu of %zu pixels changed\n", label, changed, silhouette);
        EXPECT_LE(changed, silhouette / 1000) << label << ": culling back faces changed the silhouette";

        // The independent path: pose_model's world-space vertices, not the GPU's palettes.
        software.clear();
        raster::RasterOptions options;
        options.mode = raster::ShadeMode::mask;
        options.cull_back_faces = false;
        const auto posed = animation::pose_model(model, clip, moment.seconds);
        for (std::size_t m = 0; m < model.meshes.size(); ++m)
            raster::render_mesh(software, {posed[m].positions, posed[m].normals, model.meshes[m].indices},
                                projection * view, glm::mat4(1.0f), options);
        const raster::Image& cpu_image = software.color;

        engine::save_image(gpu_image, out / (std::string(label) + "_gpu.png"));
        engine::save_image(cpu_image, out / (std::string(label) + "_software.png"));
        engine::save_image(overlay(gpu_image, cpu_image), out / (std::string(label) + "_overlay.png"));

        const auto overlap = tooling::compare_silhouettes(gpu_image, cpu_image, drawn);
        const double iou = overlap.iou();
        std::printf("silhouette %s: IoU %.5f (both %zu, GPU only %zu, software only %zu)\n", label, iou,
                    overlap.both, overlap.only_first, overlap.only_second);
        RecordProperty(std::string("iou_") + label, std::to_string(iou));
        // Empty against empty would score 1: the character must cover a real part of the frame,
        // and all of it must be inside the frame.
        EXPECT_GT(overlap.both, std::size_t(width * height / 20)) << label;
        EXPECT_EQ(border_pixels(gpu_image), 0) << label << ": the character touches the frame's edge";
        EXPECT_GE(iou, 0.98) << label << ": GPU only " << overlap.only_first << ", software only "
                             << overlap.only_second << "; see " << (out / (std::string(label) + "_overlay.png"));
    }
    EXPECT_EQ(context->error_count(), 0);
}

INSTANTIATE_TEST_SUITE_P(Apis, Silhouette, ::testing::Values("gl33", "gles30"),
                         [](const auto& info) { return info.param; });

}  // namespace
