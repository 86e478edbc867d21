// Shadow maps on the GPU (headless EGL, both APIs): the shadow lands where the light projection
// says, no acne on a plane facing the light, outside the map reads lit, and stable cascades
// do not change the shadow term while the camera moves by a fraction of a texel.
#include <sinew/animation/error.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/shadows/cascades.hpp>
#include <sinew/shadows/shadow_map.hpp>
#include <sinew/shadows/shadow_map_view.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "../worst.hpp"

namespace {

using namespace sinew;
using namespace sinew::shadows;
namespace fs = std::filesystem;

constexpr int width = 320, height = 200;
constexpr const char* pcf_3x3 = "#define SINEW_SHADOW_PCF_RADIUS 1\n";
constexpr float aspect = float(width) / float(height);

struct Object {
    const engine::Mesh* mesh;
    glm::mat4 model;
    bool caster = true;
    bool receiver = true;
};

class ShadowGl : public ::testing::TestWithParam<engine::Api> {
protected:
    void SetUp() override {
        engine::ContextDesc desc;
        desc.api = GetParam();
        context_ = platform::create_headless_context(desc);
        depth_ = build_depth_programs(library_, GetParam());
        // The receivers: the lit pass's default kernel (one hardware 2x2 tap), and 3x3 of them.
        term_ = engine::build_program(library_, GetParam(), {"shadow_term.vert", "shadow_term.frag"});
        term_3x3_ = engine::build_program(library_, GetParam(), {"shadow_term.vert", "shadow_term.frag", pcf_3x3});
        plane_ = engine::upload(engine::make_plane(20.0f));
        cube_ = engine::upload(engine::make_cube(0.5f));
        target_ = engine::RenderTarget(width, height);
    }
    void TearDown() override {
        EXPECT_EQ(context_->check_errors("test end"), 0);
        EXPECT_EQ(context_->error_count(), 0) << "GL errors";
    }

    // The shadow term seen by `view_camera` with cascades `set` (fitted to cascade_view).
    // mode 0: r = visibility, g = (cascade + 1) / 8; mode 2: shaded and tinted by cascade.
    raster::Image render(const CascadeSet& set, ShadowMapArray& maps, const std::vector<Object>& objects,
                         const engine::Camera& view_camera, const glm::mat4& cascade_view, int mode = 0,
                         const DepthBias& bias = {}) {
        maps.render(set, bias, [&](CascadeLayer& layer) {
            layer.admit_all();  // the objects have no boxes: every caster goes into every layer
            for (const Object& o : objects) {
                if (!o.caster) continue;
                DepthUniforms(depth_.static_mesh).set(layer.cascade().light_view_proj, o.model);
                o.mesh->draw();
            }
        });
        return receive(set, maps, objects, view_camera, cascade_view, mode, bias);
    }

    // The single map's shadow term on the ground plane seen by `camera` (mode 0: r = visibility),
    // with `program` built for SINEW_SHADOW_SINGLE over a map already drawn.
    raster::Image receive_single(const engine::Program& program, const LightMatrices& light, const ShadowMap& map,
                                 const engine::Camera& camera) {
        target_.bind();
        glClearColor(0, 0, 0, 1);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        SingleShadowUniforms(program).apply(light, map, 2);
        const glm::mat4 view = camera.view(), projection = camera.projection(aspect), model(1.0f);
        glUniformMatrix4fv(program.uniform("uView"), 1, GL_FALSE, &view[0][0]);
        glUniformMatrix4fv(program.uniform("uProjection"), 1, GL_FALSE, &projection[0][0]);
        glUniformMatrix4fv(program.uniform("uModel"), 1, GL_FALSE, &model[0][0]);
        glUniform1i(program.uniform("uShadowTermMode"), 0);
        plane_.draw();
        raster::Image image = target_.read();
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        return image;
    }

    // The receiver pass alone, over maps already drawn.
    raster::Image receive(const CascadeSet& set, ShadowMapArray& maps, const std::vector<Object>& objects,
                          const engine::Camera& view_camera, const glm::mat4& cascade_view, int mode = 0,
                          const DepthBias& bias = {}) {
        target_.bind();
        glClearColor(0, 0, 0, 1);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        ShadowSampling sampling;
        sampling.normal_offset_texels = bias.normal_offset_texels;
        const engine::Program& term = wide_kernel_ ? term_3x3_ : term_;
        ShadowUniforms(term).apply(set, maps, 1, sampling);
        const glm::mat4 view = view_camera.view(), projection = view_camera.projection(aspect);
        glUniformMatrix4fv(term.uniform("uView"), 1, GL_FALSE, &view[0][0]);
        glUniformMatrix4fv(term.uniform("uProjection"), 1, GL_FALSE, &projection[0][0]);
        glUniformMatrix4fv(term.uniform("uCascadeView"), 1, GL_FALSE, &cascade_view[0][0]);
        glUniform1i(term.uniform("uShadowTermMode"), mode);
        const glm::vec3 base(0.85f, 0.82f, 0.78f);
        glUniform3fv(term.uniform("uBaseColor"), 1, &base[0]);
        for (const Object& o : objects) {
            if (!o.receiver) continue;
            glUniformMatrix4fv(term.uniform("uModel"), 1, GL_FALSE, &o.model[0][0]);
            o.mesh->draw();
        }
        raster::Image image = target_.read();
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        return image;
    }

    // The world point on the plane y = 0 under pixel (x, y) of the camera.
    static glm::vec3 plane_point(const engine::Camera& camera, int x, int y) {
        const glm::mat4 inverse = glm::inverse(camera.view_projection(aspect));
        const glm::vec2 ndc((float(x) + 0.5f) / float(width) * 2.0f - 1.0f, 1.0f - (float(y) + 0.5f) / float(height) * 2.0f);
        glm::vec4 a = inverse * glm::vec4(ndc, -1.0f, 1.0f), b = inverse * glm::vec4(ndc, 1.0f, 1.0f);
        const glm::vec3 p = glm::vec3(a) / a.w, q = glm::vec3(b) / b.w;
        const float t = p.y / (p.y - q.y);
        return p + (q - p) * t;
    }

    void save(const raster::Image& image, const std::string& name) {
        const fs::path out = fs::path(SINEW_TEST_OUT) / "shadows";
        fs::create_directories(out);
        engine::save_image(image, out / (name + "_" + std::string(engine::api_name(GetParam())) + ".png"));
    }

    static float visibility(const raster::Image& image, int x, int y) { return float(image.pixel(x, y)[0]) / 255.0f; }
    // Mode 0 writes a cascade index or a visibility or a Lambert term on every surface pixel;
    // the background is cleared to black.
    static bool is_surface(const raster::Image& image, int x, int y) {
        const auto* p = image.pixel(x, y);
        return p[0] > 0 || p[1] > 0 || p[2] > 0;
    }

    std::unique_ptr<engine::Context> context_;
    engine::ShaderLibrary library_;
    DepthPrograms depth_;
    engine::Program term_, term_3x3_;
    bool wide_kernel_ = false;  // receive() through term_3x3_
    engine::Mesh plane_, cube_;
    engine::RenderTarget target_;
};

engine::Camera look(glm::vec3 position, glm::vec3 target, float fov = 50.0f, float near_plane = 0.5f,
                    float far_plane = 60.0f) {
    engine::Camera c;
    c.position = position;
    c.target = target;
    c.fov_y_degrees = fov;
    c.near_plane = near_plane;
    c.far_plane = far_plane;
    return c;
}

TEST_P(ShadowGl, BoxShadowLandsWhereTheLightProjectionSays) {
    const engine::Camera camera = look({0, 7, 6}, {0, 0, 0});
    const glm::mat4 box = glm::scale(glm::translate(glm::mat4(1), {0.0f, 2.0f, 0.0f}), glm::vec3(2.0f));
    CascadeSettings settings;
    settings.count = 2;
    settings.resolution = 1024;
    const Aabb scene{{-20, -0.1f, -20}, {20, 3.1f, 20}};
    const CascadeSet set = compute_cascades(settings, cascade_camera(camera, aspect), {0, -1, 0}, scene);
    ShadowMapArray maps(settings.resolution, settings.count);
    // The plane alone receives, so every pixel shows the plane; the box only casts.
    const raster::Image term =
        render(set, maps, {{&plane_, glm::mat4(1)}, {&cube_, box, true, false}}, camera, camera.view());

    const glm::mat4 view = camera.view();
    int shadowed = 0, lit = 0, wrong = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::vec3 p = plane_point(camera, x, y);
            const float depth = -(view * glm::vec4(p, 1)).z;
            int cascade = -1;
            for (int i = 0; i < set.count && cascade < 0; ++i)
                if (depth < set.splits[std::size_t(i) + 1]) cascade = i;
            if (cascade < 0) continue;
            const Cascade& c = set.cascades[std::size_t(cascade)];
            // Where the projection puts this point and the box's footprint, in texels.
            const glm::vec3 t = shadow_texel_position(c, settings.resolution, p);
            glm::vec2 lo(1e9f), hi(-1e9f);
            for (const glm::vec3& corner : Aabb{{-1.0f, 1.0f, -1.0f}, {1.0f, 3.0f, 1.0f}}.corners()) {
                const glm::vec3 b = shadow_texel_position(c, settings.resolution, corner);
                lo = glm::min(lo, glm::vec2(b));
                hi = glm::max(hi, glm::vec2(b));
            }
            // 3 texels of slack for the 3x3 kernel and the bilinear taps, in the coarser of this
            // cascade and the next one (which the blend band mixes in).
            const float coarsest = cascade + 1 < set.count ? set.cascades[std::size_t(cascade) + 1].texel_world_size
                                                           : c.texel_world_size;
            const float margin = 3.0f * coarsest / c.texel_world_size;
            const bool inside = t.x > lo.x + margin && t.x < hi.x - margin && t.y > lo.y + margin && t.y < hi.y - margin;
            const bool outside = t.x < lo.x - margin || t.x > hi.x + margin || t.y < lo.y - margin || t.y > hi.y + margin;
            const float v = visibility(term, x, y);
            if (inside) {
                ++shadowed;
                if (v > 0.05f) ++wrong;
            } else if (outside) {
                ++lit;
                if (v < 0.95f) ++wrong;
            }
        }
    EXPECT_GT(shadowed, 500) << "the box's shadow should cover a good patch of the frame";
    EXPECT_GT(lit, 20000);
    EXPECT_EQ(wrong, 0) << "pixels whose shadow term disagrees with the light projection";

    // A frame to look at: the box drawn too, tinted by cascade; and the shadow-map layers.
    save(render(set, maps, {{&plane_, glm::mat4(1)}, {&cube_, box}}, camera, camera.view(), 2), "box_tinted");
    save(render(set, maps, {{&plane_, glm::mat4(1)}, {&cube_, box}}, camera, camera.view(), 1), "box_lit");
    const ShadowMapView view_layers(library_, GetParam());
    const raster::Image layers = view_layers.render(maps, 256);
    EXPECT_EQ(layers.width, 2 * 256 + 4);
    // The box is the only thing above the plane: its depth is nearer the light (darker).
    const auto* centre = layers.pixel(128, 128);
    const auto* edge = layers.pixel(8, 8);
    EXPECT_LT(centre[0], edge[0]) << "cascade 0 should show the box darker than the plane";
    save(layers, "box_shadowmaps");
}

// PCF radius 1 is the 3x3-texel tent: a pixel's visibility is the sum over the nine texels
// around the one its point lies in of (1 - f, 1, f) x (1 - g, 1, g) / 4 where the texel is lit,
// f, g the point's place within its texel. Checked against a CPU model of the texels the box
// covers, under a light straight down (no normal offset) on big texels, so that each texel
// spans many pixels and every weight shows: the cascades' kernel and the single map's.
TEST_P(ShadowGl, TheThreeByThreeKernelIsATentOverNineTexels) {
    const engine::Camera camera = look({0.2f, 5.0f, 2.5f}, {0.2f, 0.0f, 0.0f}, 50.0f, 0.5f, 9.0f);
    constexpr int resolution = 64;
    const Aabb scene{{-20, -0.1f, -20}, {20, 1.6f, 20}};
    const glm::vec3 box_min(-0.63f, 0.8f, -0.91f), box_max(0.77f, 1.5f, 0.42f);
    const glm::mat4 box = glm::scale(glm::translate(glm::mat4(1), (box_min + box_max) * 0.5f), box_max - box_min);
    const glm::mat4 view = camera.view();

    // Every pixel of the plane whose point `reads` says is in the map, against the tent.
    auto check = [&](const raster::Image& term, const glm::mat4& light_view_proj, const std::function<bool(glm::vec3)>& reads,
                     const char* what) {
        const glm::mat4 to_world = glm::inverse(light_view_proj);
        // Texel (i, j) is in the box's shadow when its centre, seen straight down, lies over the
        // box; within 1 mm of an edge it could round either way.
        auto covered = [&](int i, int j, bool& unsure) {
            const glm::vec2 ndc((float(i) + 0.5f) / float(resolution) * 2.0f - 1.0f,
                                (float(j) + 0.5f) / float(resolution) * 2.0f - 1.0f);
            const glm::vec4 w = to_world * glm::vec4(ndc, 0.0f, 1.0f);
            const glm::vec2 p = glm::vec2(w.x, w.z) / w.w;
            const float inside = std::min({p.x - box_min.x, box_max.x - p.x, p.y - box_min.z, box_max.z - p.y});
            unsure = unsure || std::abs(inside) < 1e-3f;
            return inside > 0.0f;
        };
        int checked = 0, partial = 0, wrong = 0;
        float worst = 0.0f;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const glm::vec3 p = plane_point(camera, x, y);
                if (!reads(p)) continue;
                const glm::vec4 clip = light_view_proj * glm::vec4(p, 1.0f);
                const glm::vec2 t = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * float(resolution);
                const glm::vec2 base = glm::floor(t);
                const glm::vec2 f = t - base;
                // Within a thousandth of a texel of a texel border the pixel may land either side.
                if (std::min({f.x, 1.0f - f.x, f.y, 1.0f - f.y}) < 1e-3f) continue;
                const int i0 = int(base.x), j0 = int(base.y);
                if (i0 < 1 || j0 < 1 || i0 + 1 >= resolution || j0 + 1 >= resolution) continue;
                const std::array<float, 3> wx{1.0f - f.x, 1.0f, f.x}, wy{1.0f - f.y, 1.0f, f.y};
                float expected = 0.0f;
                bool unsure = false;
                for (int dj = 0; dj < 3; ++dj)
                    for (int di = 0; di < 3; ++di)
                        if (!covered(i0 + di - 1, j0 + dj - 1, unsure))
                            expected += wx[std::size_t(di)] * wy[std::size_t(dj)] * 0.25f;
                if (unsure) continue;
                ++checked;
                if (expected > 0.02f && expected < 0.98f) ++partial;
                const float error = std::abs(visibility(term, x, y) - expected);
                worst = sinew::test::worse(worst, error);
                if (error > 2.5f / 255.0f) ++wrong;
            }
        EXPECT_GT(checked, 20000) << what;
        EXPECT_GT(partial, 1000) << what << ": pixels on the kernel's slope, where the weights show";
        EXPECT_EQ(wrong, 0) << what << ": pixels off the tent by more than 2.5/255 (worst " << worst * 255.0f << "/255)";
    };

    CascadeSettings settings;
    settings.count = 1;
    settings.resolution = resolution;
    const CascadeSet set = compute_cascades(settings, cascade_camera(camera, aspect), {0, -1, 0}, scene);
    ShadowMapArray maps(resolution, settings.count, cascade_depth_bits_for(1, false));
    // A sampler object without compare left on the map's unit, as PCSS's depth reads leave one
    // on the unit above its own: apply() must take it off, or every tap reads raw depth.
    GLuint stale = 0;
    glGenSamplers(1, &stale);
    glSamplerParameteri(stale, GL_TEXTURE_COMPARE_MODE, GL_NONE);
    glSamplerParameteri(stale, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glSamplerParameteri(stale, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindSampler(1, stale);
    wide_kernel_ = true;
    const raster::Image term =
        render(set, maps, {{&plane_, glm::mat4(1)}, {&cube_, box, true, false}}, camera, camera.view());
    wide_kernel_ = false;
    GLint bound = -1;
    glActiveTexture(GL_TEXTURE1);
    glGetIntegerv(GL_SAMPLER_BINDING, &bound);
    glActiveTexture(GL_TEXTURE0);
    EXPECT_EQ(bound, 0) << "the map's unit keeps the array's own compare sampling";
    glBindSampler(1, 0);
    glDeleteSamplers(1, &stale);
    check(term, set.cascades[0].light_view_proj, [&](glm::vec3 p) {
        const float depth = -(view * glm::vec4(p, 1)).z;
        return depth > set.splits[0] + 0.01f && depth < set.splits[1] - 0.01f;
    }, "cascade");
    save(term, "tent_3x3");
    const engine::Program single = engine::build_program(
        library_, GetParam(), {"shadow_term.vert", "shadow_term.frag", std::string(pcf_3x3) + "#define SINEW_SHADOW_SINGLE 1\n"});
    const ShadowMap map(resolution);
    const LightMatrices light = directional_light({0, -1, 0}, Aabb{{-4, -0.1f, -4}, {4, 1.6f, 4}}, resolution);
    map.render(light, DepthBias{}, [&](const LightMatrices& l) {
        DepthUniforms(depth_.static_mesh).set(l.view_proj, box);
        cube_.draw();
    });
    const raster::Image single_term = receive_single(single, light, map, camera);
    check(single_term, light.view_proj, [](glm::vec3 p) { return std::abs(p.x) < 3.9f && std::abs(p.z) < 3.9f; }, "single map");
    save(single_term, "tent_3x3_single");
}

TEST_P(ShadowGl, NoAcneOnAPlaneFacingTheLight) {
    const engine::Camera camera = look({0, 6, 12}, {0, 0, -10}, 60.0f, 0.5f, 80.0f);
    for (const bool wide : {false, true})
    for (const glm::vec3 light : {glm::vec3(0, -1, 0), glm::vec3(-0.4f, -1.0f, -0.3f), glm::vec3(0.7f, -0.5f, 0.2f)}) {
        wide_kernel_ = wide;
        CascadeSettings settings;
        settings.count = 4;
        settings.resolution = 1024;
        const Aabb scene{{-20, -0.1f, -20}, {20, 0.1f, 20}};
        const CascadeSet set = compute_cascades(settings, cascade_camera(camera, aspect), light, scene);
        for (const int bits : {16, 24}) {
            ShadowMapArray maps(settings.resolution, settings.count, bits);
            auto acne_fraction = [&](const DepthBias& bias) {
                const raster::Image term = render(set, maps, {{&plane_, glm::mat4(1)}}, camera, camera.view(), 0, bias);
                int surface = 0, acne = 0;
                for (int y = 0; y < height; ++y)
                    for (int x = 0; x < width; ++x) {
                        if (!is_surface(term, x, y)) continue;
                        ++surface;
                        if (visibility(term, x, y) < 0.99f) ++acne;
                    }
                EXPECT_GT(surface, width * height / 3);
                return double(acne) / double(std::max(surface, 1));
            };
            const double biased = acne_fraction(DepthBias{});
            const double unbiased = acne_fraction(DepthBias{0.0f, 0.0f, 0.0f});
            std::printf("%s, %d bits, light (%g, %g, %g): self-shadowed plane pixels %.4f%% with the default bias, "
                        "%.2f%% without\n",
                        wide ? "3x3 taps" : "1 tap", bits, double(light.x), double(light.y), double(light.z), 100 * biased,
                        100 * unbiased);
            EXPECT_LE(biased, 0.001) << bits << " bits, light (" << light.x << ", " << light.y << ", " << light.z << ")";
            // The contrast: a slanted light without bias does show acne, so the check can see it.
            if (light.x != 0.0f) {
                EXPECT_GT(unbiased, 0.01);
            }
        }
    }
}

// The constant bias is a world distance (constant_texels of the cascade's texel), whatever the
// depth format's bits: a light straight down, a caster plane and a receiver plane under it, the
// bias alone (no slope part, no normal offset). A receiver half the bias below the caster reads
// lit (the caster's depth moved past it), one three times the bias below reads dark: GL leaves
// the resolvable difference a polygon-offset unit stands for to the implementation, one or two
// steps of the format (llvmpipe takes two, so its offset is twice depth_units_for's).
TEST_P(ShadowGl, TheConstantBiasIsTheSameWorldDistanceAtEitherDepth) {
    const engine::Camera camera = look({0, 6, 12}, {0, 0, -10}, 60.0f, 0.5f, 40.0f);
    CascadeSettings settings;
    settings.count = 1;
    settings.resolution = 512;
    const Aabb scene{{-20, -2, -20}, {20, 0.5f, 20}};
    const CascadeSet set = compute_cascades(settings, cascade_camera(camera, aspect), {0, -1, 0}, scene);
    const DepthBias bias{0.0f, 4.0f, 0.0f};
    const float world = bias.constant_texels * set.cascades[0].texel_world_size;
    for (const int bits : {16, 24}) {
        ShadowMapArray maps(settings.resolution, 1, bits);
        for (const float below : {0.5f * world, 3.0f * world}) {
            const glm::mat4 receiver = glm::translate(glm::mat4(1), {0.0f, -below, 0.0f});
            const std::vector<Object> objects = {{&plane_, glm::mat4(1), true, false}, {&plane_, receiver, false, true}};
            const raster::Image term = render(set, maps, objects, camera, camera.view(), 0, bias);
            int surface = 0, lit = 0;
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x) {
                    if (!is_surface(term, x, y)) continue;
                    ++surface;
                    if (visibility(term, x, y) > 0.99f) ++lit;
                }
            ASSERT_GT(surface, width * height / 3);
            const double share = double(lit) / double(surface);
            if (below < world) {
                EXPECT_GT(share, 0.999) << bits << " bits: a receiver half the bias (" << world << ") below reads lit";
            } else {
                EXPECT_LT(share, 0.001) << bits << " bits: a receiver three times the bias (" << world
                                        << ") below reads dark";
            }
        }
    }
}

// Each pixel reads the cascade its view depth falls in, and across the blend band at a slice's
// far end the share of pixels reading the next cascade grows from 0 to 1 (the dither), as the
// CPU computes both from the set's splits and band.
TEST_P(ShadowGl, EachPixelReadsItsSliceAndTheBandsDitherAcross) {
    const engine::Camera camera = look({0, 6, 12}, {0, 0, -10}, 60.0f, 0.5f, 80.0f);
    CascadeSettings settings;
    settings.count = 4;
    settings.resolution = 512;
    settings.blend_band = 0.2f;
    const Aabb scene{{-20, -0.1f, -20}, {20, 0.1f, 20}};
    const CascadeSet set = compute_cascades(settings, cascade_camera(camera, aspect), {-0.3f, -1.0f, -0.2f}, scene);
    ShadowMapArray maps(settings.resolution, settings.count);
    const raster::Image term = render(set, maps, {{&plane_, glm::mat4(1)}}, camera, camera.view());
    const glm::mat4 view = camera.view();
    constexpr int bins = 4;
    std::array<std::array<int, bins>, max_cascades> next{}, all{};
    std::array<std::array<double, bins>, max_cascades> into_sum{};  // the expected share: the mean depth into the band
    int checked = 0, wrong = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            if (!is_surface(term, x, y)) continue;
            const float d = -(view * glm::vec4(plane_point(camera, x, y), 1.0f)).z;
            const int read = int(std::lround(float(term.pixel(x, y)[1]) / 255.0f * 8.0f)) - 1;
            int slice = -1;
            for (int i = 0; i < set.count; ++i)
                if (d >= set.splits[std::size_t(i)] && d < set.splits[std::size_t(i) + 1]) slice = i;
            // Pixels within a thousandth of a boundary may round either way.
            bool near_edge = false;
            for (int i = 0; i <= set.count; ++i) near_edge |= std::abs(d - set.splits[std::size_t(i)]) < 1e-3f * d;
            if (near_edge) continue;
            const float far = slice >= 0 ? set.splits[std::size_t(slice) + 1] : 0.0f;
            const float band = slice >= 0 ? set.blend_band * (far - set.splits[std::size_t(slice)]) : 0.0f;
            if (slice >= 0 && slice + 1 < set.count && d >= far - band) {
                const float into = (d - (far - band)) / band;  // 0 .. 1 across the band
                const int bin = std::min(bins - 1, int(into * bins));
                ++all[std::size_t(slice)][std::size_t(bin)];
                into_sum[std::size_t(slice)][std::size_t(bin)] += into;
                if (read == slice + 1) ++next[std::size_t(slice)][std::size_t(bin)];
                else if (read != slice) ++wrong;
            } else {
                ++checked;
                if (read != slice) ++wrong;
            }
        }
    EXPECT_GT(checked, width * height / 4);
    EXPECT_EQ(wrong, 0) << "pixels reading a cascade their view depth does not give";
    int measured = 0;
    for (int i = 0; i + 1 < set.count; ++i)
        for (int b = 0; b < bins; ++b) {
            if (all[std::size_t(i)][std::size_t(b)] < 200) continue;  // too few pixels to measure a share
            ++measured;
            const double n = all[std::size_t(i)][std::size_t(b)];
            EXPECT_NEAR(next[std::size_t(i)][std::size_t(b)] / n, into_sum[std::size_t(i)][std::size_t(b)] / n, 0.08)
                << "band into cascade " << i + 1 << ", quarter " << b;
        }
    EXPECT_GE(measured, 6) << "quarters of bands with pixels enough to measure";
}

// No seams at cascade borders: a long slab hovers over the ground under a light from straight
// above, so its shadow is exactly its footprint; the camera walks forward so every split
// sweeps across that shadow, and every ground pixel well inside it reads dark, whichever
// cascade (or dithered band) it falls in, with both kernels.
TEST_P(ShadowGl, NoSeamsWhereTheCameraWalksAcrossCascadeBorders) {
    const glm::mat4 slab = glm::scale(glm::translate(glm::mat4(1), {0.0f, 1.25f, -16.0f}), glm::vec3(2.0f, 0.5f, 28.0f));
    const std::vector<Object> objects = {{&plane_, glm::mat4(1)}, {&cube_, slab, true, false}};  // the slab: not drawn
    const glm::vec3 light(0.0f, -1.0f, 0.0f);
    const Aabb scene{{-20, -0.1f, -20}, {20, 2.0f, 20}};
    CascadeSettings settings;
    settings.count = 4;
    settings.resolution = 1024;
    ShadowMapArray maps(settings.resolution, settings.count);
    for (const bool wide : {false, true}) {
        wide_kernel_ = wide;
        int checked = 0, lit = 0;
        std::array<int, 4> per_cascade{};
        for (int frame = 0; frame < 8; ++frame) {
            const engine::Camera camera = look({0.4f, 3.0f, 5.0f - 0.9f * float(frame)}, {0.0f, 0.0f, -12.0f - 0.9f * float(frame)},
                                               50.0f, 0.5f, 40.0f);
            const CascadeSet set = compute_cascades(settings, cascade_camera(camera, aspect), light, scene);
            const raster::Image term = render(set, maps, objects, camera, camera.view());
            const glm::mat4 vp = camera.view_projection(aspect);
            // Ground points 0.2 inside the slab's footprint (x -1..1, z -30..-2).
            for (float z = -29.8f; z <= -2.2f; z += 0.05f)
                for (float x = -0.8f; x <= 0.8f; x += 0.1f) {
                    const glm::vec4 clip = vp * glm::vec4(x, 0.0f, z, 1.0f);
                    if (clip.w <= 0.0f) continue;
                    const int px = int((clip.x / clip.w * 0.5f + 0.5f) * float(width));
                    const int py = int((0.5f - clip.y / clip.w * 0.5f) * float(height));
                    if (px < 0 || py < 0 || px >= width || py >= height || !is_surface(term, px, py)) continue;
                    const int cascade = int(std::lround(term.pixel(px, py)[1] / 255.0f * 8.0f)) - 1;
                    if (cascade < 0 || cascade > 3) continue;  // past the last split: lit by design
                    ++checked;
                    ++per_cascade[std::size_t(cascade)];
                    lit += visibility(term, px, py) > 0.1f;
                }
        }
        std::printf("[%s, %s] seam walk: %d shadowed ground samples (per cascade %d %d %d %d), %d read lit\n",
                    std::string(engine::api_name(GetParam())).c_str(), wide ? "3x3 taps" : "1 tap", checked,
                    per_cascade[0], per_cascade[1], per_cascade[2], per_cascade[3], lit);
        // The slab's shadow lies past the near cascade (the camera is 3 up); the other three
        // each hold part of it as the walk sweeps the two borders between them across it.
        for (int c = 1; c < 4; ++c) EXPECT_GT(per_cascade[std::size_t(c)], 50) << "cascade " << c << " saw the shadow";
        EXPECT_EQ(lit, 0);
    }
}

TEST_P(ShadowGl, OutsideTheMapReadsLit) {
    // Cascades fitted to a narrow camera; an overview camera sees the plane far beyond its map.
    const engine::Camera narrow = look({0, 4, 6}, {0, 0, 0}, 20.0f, 0.5f, 10.0f);
    const engine::Camera overview = look({0, 40, 0.01f}, {0, 0, 0}, 60.0f, 1.0f, 100.0f);
    CascadeSettings settings;
    settings.count = 1;
    settings.resolution = 512;
    // A slab covering everything: every texel of the map is in shadow, the edges included,
    // so clamp-to-edge would smear shadow over the whole plane.
    const glm::mat4 slab = glm::scale(glm::translate(glm::mat4(1), {0, 3, 0}), {80, 0.2f, 80});
    const Aabb scene{{-40, -0.1f, -40}, {40, 3.2f, 40}};
    const CascadeSet set = compute_cascades(settings, cascade_camera(narrow, aspect), {0, -1, 0}, scene);
    ShadowMapArray maps(settings.resolution, 1);
    const raster::Image term =
        render(set, maps, {{&plane_, glm::mat4(1)}, {&cube_, slab, true, false}}, overview, narrow.view());
    const Cascade& c = set.cascades[0];
    const glm::mat4 narrow_view = narrow.view();
    int inside = 0, outside = 0, wrong = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            if (!is_surface(term, x, y)) continue;
            const glm::vec3 p = plane_point(overview, x, y);
            const float depth = -(narrow_view * glm::vec4(p, 1)).z;
            if (depth < set.splits[0] + 0.2f || depth > set.splits[1] - 0.2f) continue;
            const glm::vec3 t = shadow_texel_position(c, settings.resolution, p);
            const float m = 3.0f, r = float(settings.resolution);
            const bool in = t.x > m && t.x < r - m && t.y > m && t.y < r - m;
            const bool out = t.x < -m || t.x > r + m || t.y < -m || t.y > r + m;
            const float v = visibility(term, x, y);
            if (in) {
                ++inside;
                if (v > 0.05f) ++wrong;
            } else if (out) {
                ++outside;
                if (v < 0.99f) ++wrong;
            }
        }
    EXPECT_GT(inside, 100);
    EXPECT_GT(outside, 1000);
    EXPECT_EQ(wrong, 0);
    save(term, "outside_map_term");
}

// A static scene; only the camera the cascades follow moves, by a fraction of the finest
// texel per frame, so any change in the picture is the shadow swimming (the view stays put).
double changed_fraction(ShadowGl& test, bool stable, std::vector<Object> objects, const engine::Camera& view,
                        raster::Image* last_frame,
                        const std::function<raster::Image(const CascadeSet&, ShadowMapArray&,
                                                          const std::vector<Object>&, const engine::Camera&,
                                                          const glm::mat4&)>& render,
                        bool depth_fit = false) {
    CascadeSettings settings;
    settings.count = 4;
    settings.resolution = 1024;
    settings.stable = stable;
    settings.depth_fit = depth_fit;
    const Aabb scene{{-20, -0.1f, -20}, {20, 4.0f, 20}};
    const glm::vec3 light(-0.4f, -1.0f, -0.3f);
    ShadowMapArray maps(settings.resolution, settings.count);
    const float texel = compute_cascades(settings, cascade_camera(view, aspect), light, scene).cascades[0].texel_world_size;
    raster::Image previous;
    double worst = 0;
    for (int frame = 0; frame < 8; ++frame) {
        engine::Camera moving = view;
        const glm::vec3 step = glm::vec3(0.37f, 0.11f, 0.23f) * texel * float(frame);
        moving.position += step;
        moving.target += step;
        const CascadeSet set = compute_cascades(settings, cascade_camera(moving, aspect), light, scene);
        const raster::Image image = render(set, maps, objects, view, moving.view());
        if (frame > 0) {
            std::size_t changed = 0;
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x)
                    if (std::abs(int(image.pixel(x, y)[0]) - int(previous.pixel(x, y)[0])) > 2) ++changed;
            worst = std::max(worst, double(changed) / double(width * height));
        }
        previous = image;
    }
    (void)test;
    if (last_frame) *last_frame = previous;
    return worst;
}

TEST_P(ShadowGl, StableCascadesDoNotSwimUnderSubTexelCameraMoves) {
    std::vector<Object> objects = {{&plane_, glm::mat4(1)}};
    // Casters at increasing distance, some rotated, so their shadow edges cross texels at angles.
    for (int i = 0; i < 6; ++i) {
        const float z = -2.0f - 5.0f * float(i) * float(i) * 0.3f - 2.0f * float(i);
        const glm::mat4 m = glm::rotate(glm::translate(glm::mat4(1), {float(i % 2) * 3.0f - 1.5f, 1.0f + 0.3f * i, z}),
                                        0.4f * float(i) + 0.3f, glm::vec3(0, 1, 0));
        objects.push_back({&cube_, glm::scale(m, glm::vec3(1.0f + 0.5f * float(i)))});
    }
    const engine::Camera view = look({0.3f, 3.0f, 6.0f}, {0.0f, 0.0f, -12.0f}, 60.0f, 0.3f, 60.0f);
    auto draw = [&](const CascadeSet& set, ShadowMapArray& maps, const std::vector<Object>& o,
                    const engine::Camera& camera, const glm::mat4& cascade_view) {
        return render(set, maps, o, camera, cascade_view);
    };
    raster::Image frame;
    for (const bool wide : {true, false}) {  // the default kernel last: its frame is saved
        wide_kernel_ = wide;
        const double stable = changed_fraction(*this, true, objects, view, &frame, draw);
        const double unstable = changed_fraction(*this, false, objects, view, nullptr, draw);
        std::printf("[%s, %s] pixels whose shadow term changed per frame (worst of 7): stable %.4f%%, unstable %.4f%%\n",
                    std::string(engine::api_name(GetParam())).c_str(), wide ? "3x3 taps" : "1 tap", 100.0 * stable,
                    100.0 * unstable);
        EXPECT_LT(stable, 0.001);
        EXPECT_GT(unstable, stable) << "the tight fit should swim more than the stable one";
    }
    // Depth-fitted splits (the scene box cut to the view) hold still too: the fitted range is
    // on a grid coarser than the moves.
    const double fitted = changed_fraction(*this, true, objects, view, nullptr, draw, true);
    std::printf("[%s, depth-fitted] pixels whose shadow term changed per frame (worst of 7): %.4f%%\n",
                std::string(engine::api_name(GetParam())).c_str(), 100.0 * fitted);
    EXPECT_LT(fitted, 0.001);
    save(frame, "stability_term");
    // The same scene lit and tinted by cascade, and its four shadow-map layers, to look at.
    CascadeSettings settings;
    settings.count = 4;
    settings.resolution = 1024;
    const CascadeSet set = compute_cascades(settings, cascade_camera(view, aspect), {-0.4f, -1.0f, -0.3f},
                                            Aabb{{-20, -0.1f, -20}, {20, 4.0f, 20}});
    ShadowMapArray maps(settings.resolution, settings.count);
    save(render(set, maps, objects, view, view.view(), 2), "scene_tinted");
    save(render(set, maps, objects, view, view.view(), 1), "scene_lit");
    save(ShadowMapView(library_, GetParam()).render(maps, 200), "scene_shadowmaps");
}

// Single maps: a spot light (perspective) and a directional light (orthographic) over a box.
TEST_P(ShadowGl, SingleMapShadowLandsWhereTheLightProjectionSays) {
    const engine::Program program = engine::build_program(
        library_, GetParam(), {"shadow_term.vert", "shadow_term.frag", std::string(pcf_3x3) + "#define SINEW_SHADOW_SINGLE 1\n"});
    const engine::Camera camera = look({0, 7, 6}, {0, 0, 0});
    const glm::mat4 box = glm::scale(glm::translate(glm::mat4(1), {0.0f, 2.0f, 0.0f}), glm::vec3(2.0f));
    const Aabb box_bounds{{-1.0f, 1.0f, -1.0f}, {1.0f, 3.0f, 1.0f}};
    const ShadowMap map(1024);
    const int resolution = map.resolution();
    const LightMatrices lights[] = {
        spot_light({0, 8, 0}, {0, -1, 0}, 70.0f, 0.5f, 20.0f, resolution),
        directional_light({0, -1, 0}, Aabb{{-20, -0.1f, -20}, {20, 3.1f, 20}}, resolution),
    };
    for (const LightMatrices& light : lights) {
        map.render(light, DepthBias{}, [&](const LightMatrices& l) {
            DepthUniforms(depth_.static_mesh).set(l.view_proj, box);
            cube_.draw();
            DepthUniforms(depth_.static_mesh).set(l.view_proj, glm::mat4(1));
            plane_.draw();
        });
        const raster::Image term = receive_single(program, light, map, camera);

        auto texel = [&](glm::vec3 p) {
            const glm::vec4 clip = light.view_proj * glm::vec4(p, 1.0f);
            return (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * float(resolution);
        };
        glm::vec2 lo(1e9f), hi(-1e9f);
        for (const glm::vec3& corner : box_bounds.corners()) {
            lo = glm::min(lo, texel(corner));
            hi = glm::max(hi, texel(corner));
        }
        int shadowed = 0, lit = 0, wrong = 0;
        const float margin = 3.0f;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const glm::vec2 t = texel(plane_point(camera, x, y));
                const float v = visibility(term, x, y);
                if (t.x > lo.x + margin && t.x < hi.x - margin && t.y > lo.y + margin && t.y < hi.y - margin) {
                    ++shadowed;
                    if (v > 0.05f) ++wrong;
                } else if (t.x < lo.x - margin || t.x > hi.x + margin || t.y < lo.y - margin || t.y > hi.y + margin) {
                    ++lit;  // inside the map or outside it (the spot's cone ends inside the frame)
                    if (v < 0.99f) ++wrong;
                }
            }
        EXPECT_GT(shadowed, 500) << (light.perspective ? "spot" : "directional");
        EXPECT_GT(lit, 20000);
        EXPECT_EQ(wrong, 0) << (light.perspective ? "spot" : "directional");
        save(term, light.perspective ? "spot_term" : "directional_term");
    }
}

// A skinned caster (every vertex on joint 0) goes through skinning.glsl in the depth pass:
// moving the joint moves the shadow.
TEST_P(ShadowGl, SkinnedCasterShadowFollowsItsPalette) {
    struct SkinnedVertex {
        glm::vec3 position;
        glm::vec3 normal;
        std::uint8_t joints[4];
        float weights[4];
    };
    const engine::MeshData cube = engine::make_cube(1.0f);
    std::vector<SkinnedVertex> vertices;
    for (const auto& v : cube.vertices) vertices.push_back({v.position, v.normal, {0, 1, 0, 0}, {1, 0, 0, 0}});
    const engine::VertexAttribute attributes[] = {
        {engine::attribute::position, 3, GL_FLOAT, offsetof(SkinnedVertex, position)},
        {engine::attribute::normal, 3, GL_FLOAT, offsetof(SkinnedVertex, normal)},
        {engine::attribute::joints, 4, GL_UNSIGNED_BYTE, offsetof(SkinnedVertex, joints), true},
        {engine::attribute::weights, 4, GL_FLOAT, offsetof(SkinnedVertex, weights)},
    };
    const engine::Mesh skinned(std::as_bytes(std::span(vertices)), GLsizei(sizeof(SkinnedVertex)), attributes,
                               cube.indices);
    const engine::Camera camera = look({0, 14, 0.01f}, {0, 0, 0});
    CascadeSettings settings;
    settings.count = 1;
    settings.resolution = 1024;
    const CascadeSet set = compute_cascades(settings, cascade_camera(camera, aspect), {0, -1, 0},
                                            Aabb{{-20, -0.1f, -20}, {20, 4.0f, 20}});
    ShadowMapArray maps(settings.resolution, 1);
    maps.set_footprint_clears(true);  // the footprint of the last shift is all this render clears
    auto pixel_of = [&](glm::vec3 p) {
        const glm::vec4 clip = camera.view_projection(aspect) * glm::vec4(p, 1);
        const glm::vec2 ndc = glm::vec2(clip) / clip.w;
        return glm::ivec2(int((ndc.x * 0.5f + 0.5f) * width), int((0.5f - ndc.y * 0.5f) * height));
    };
    for (const float shift : {0.0f, 4.0f}) {
        // Joint 0: a translation by (shift, 2.5, 0), as three rows of an affine 3x4 matrix.
        const glm::vec4 palette[3] = {{1, 0, 0, shift}, {0, 1, 0, 2.5f}, {0, 0, 1, 0}, };
        // The box the joint moves the cube to: the previous shift's footprint is what this
        // render clears, so the shadow must not stay behind there.
        const Aabb box{{shift - 1.0f, 1.5f, -1.0f}, {shift + 1.0f, 3.5f, 1.0f}};
        maps.render(set, DepthBias{}, [&](CascadeLayer& layer) {
            ASSERT_TRUE(layer.admit(box));
            DepthUniforms(depth_.skinned_mesh).set(layer.cascade().light_view_proj, glm::mat4(1));
            glUniform4fv(depth_.skinned_mesh.uniform("uPalette"), 3, &palette[0][0]);
            skinned.draw();
        });
        const raster::Image term = receive(set, maps, {{&plane_, glm::mat4(1)}}, camera, camera.view());
        const glm::ivec2 under = pixel_of({shift, 0, 0}), beside = pixel_of({shift == 0 ? 4.0f : 0.0f, 0, 0});
        EXPECT_LT(visibility(term, under.x, under.y), 0.05f) << "shift " << shift;
        EXPECT_GT(visibility(term, beside.x, beside.y), 0.95f) << "shift " << shift;
    }
}

TEST_P(ShadowGl, DepthPassRestoresTheCallersState) {
    ShadowMapArray maps(256, 2);
    CascadeSettings settings;
    settings.count = 2;
    settings.resolution = 256;
    const CascadeSet set = compute_cascades(settings, cascade_camera(look({0, 2, 5}, {0, 0, 0}), aspect), {0, -1, 0});
    target_.bind();
    glViewport(3, 4, 50, 60);
    glDisable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    int calls = 0;
    glEnable(GL_SCISSOR_TEST);
    glScissor(1, 2, 30, 40);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_FRONT);
    maps.render(set, DepthBias{}, [&](CascadeLayer& layer) {
        EXPECT_EQ(layer.index(), calls++);
        EXPECT_FALSE(glIsEnabled(GL_SCISSOR_TEST));
        EXPECT_FALSE(glIsEnabled(GL_CULL_FACE));
        GLint mode = 0;
        glGetIntegerv(GL_CULL_FACE_MODE, &mode);
        EXPECT_EQ(mode, GL_BACK);
        GLint viewport[4];
        glGetIntegerv(GL_VIEWPORT, viewport);
        EXPECT_EQ(viewport[2], 256);
        EXPECT_TRUE(glIsEnabled(GL_POLYGON_OFFSET_FILL));
    });
    EXPECT_EQ(calls, 2);
    GLint framebuffer = 0, viewport[4] = {}, func = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &framebuffer);
    glGetIntegerv(GL_VIEWPORT, viewport);
    glGetIntegerv(GL_DEPTH_FUNC, &func);
    EXPECT_EQ(GLuint(framebuffer), target_.framebuffer());
    EXPECT_EQ(viewport[0], 3);
    EXPECT_EQ(viewport[3], 60);
    EXPECT_FALSE(glIsEnabled(GL_DEPTH_TEST));
    EXPECT_FALSE(glIsEnabled(GL_POLYGON_OFFSET_FILL));
    EXPECT_EQ(func, GL_LEQUAL);
    GLint scissor[4] = {};
    glGetIntegerv(GL_SCISSOR_BOX, scissor);
    EXPECT_TRUE(glIsEnabled(GL_SCISSOR_TEST));
    EXPECT_EQ(scissor[0], 1);
    EXPECT_EQ(scissor[3], 40);
    glDisable(GL_SCISSOR_TEST);
    GLint cull_mode = 0;
    glGetIntegerv(GL_CULL_FACE_MODE, &cull_mode);
    EXPECT_TRUE(glIsEnabled(GL_CULL_FACE));
    EXPECT_EQ(cull_mode, GL_FRONT);
    glDisable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glDepthFunc(GL_LESS);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

// A caster moving between frames: the array that clears only last frame's footprints holds,
// every frame, the same layers as a fresh (fully cleared) array given the same casters. Boxes
// cross cascade edges, leave the map and come back; the camera moves too.
TEST_P(ShadowGl, FootprintClearsLeaveTheLayersAFullClearWould) {
    CascadeSettings settings;
    settings.count = 3;
    settings.resolution = 512;
    ShadowMapArray tracked(settings.resolution, settings.count);
    tracked.set_footprint_clears(true);
    const ShadowMapView view(library_, GetParam());
    const Aabb scene{{-30, -0.1f, -40}, {30, 6.0f, 10}};
    auto fill = [&](ShadowMapArray& maps, const CascadeSet& set, const std::vector<Aabb>& boxes) {
        maps.render(set, DepthBias{}, [&](CascadeLayer& layer) {
            for (const Aabb& b : boxes) {
                if (!layer.admit(b)) continue;
                const glm::mat4 model = glm::scale(glm::translate(glm::mat4(1), (b.min + b.max) * 0.5f), b.max - b.min);
                DepthUniforms(depth_.static_mesh).set(layer.cascade().light_view_proj, model);
                cube_.draw();  // make_cube(0.5): the unit box, scaled to b
            }
        });
    };
    std::size_t cleared_rects = 0;
    for (int frame = 0; frame < 8; ++frame) {
        const float t = float(frame);
        std::vector<Aabb> boxes;
        for (int i = 0; i < 5; ++i) {
            // Drifting along z through the cascades; box 4 jumps out of the map and back.
            const float z = 2.0f - 4.0f * float(i) - 1.5f * t * float(i % 3);
            const glm::vec3 c(2.0f * std::sin(t + float(i)), 1.0f + 0.5f * float(i), i == 4 && frame % 3 == 1 ? 500.0f : z);
            boxes.push_back({c - glm::vec3(0.5f, 1.0f, 0.5f), c + glm::vec3(0.5f, 1.0f, 0.5f)});
        }
        const engine::Camera camera = look({0.3f * t, 4, 8 - 0.5f * t}, {0, 0, -6});
        const CascadeSet set = compute_cascades(settings, cascade_camera(camera, aspect), glm::normalize(glm::vec3(0.4f, -1, -0.3f)), scene);
        for (int i = 0; i < settings.count; ++i) cleared_rects += tracked.drawn(i).size();
        fill(tracked, set, boxes);
        ShadowMapArray fresh(settings.resolution, settings.count);
        fill(fresh, set, boxes);
        const raster::Image a = view.render(tracked, settings.resolution), b = view.render(fresh, settings.resolution);
        ASSERT_EQ(a.rgba.size(), b.rgba.size());
        std::size_t differ = 0;
        for (std::size_t k = 0; k < a.rgba.size(); ++k) differ += a.rgba[k] != b.rgba[k];
        ASSERT_EQ(differ, 0u) << "frame " << frame << ": a footprint clear left depth behind";
        if (frame == 7) save(a, "footprint_layers");
        // The footprints are small: far from a whole layer each.
        for (int i = 0; i < settings.count; ++i) {
            long long area = 0;
            for (const TexelRect& r : tracked.drawn(i)) area += r.area();
            EXPECT_LT(area * 4, (long long)settings.resolution * settings.resolution) << "layer " << i;
        }
    }
    EXPECT_GT(cleared_rects, 10u) << "the test should have exercised scissored clears";
}

// Footprints merge where they overlap, collapse past 16 apart, and invalidate() asks for whole
// clears.
TEST_P(ShadowGl, FootprintsMergeAndInvalidateClearsWhole) {
    CascadeSettings settings;
    settings.count = 1;
    settings.resolution = 256;
    ShadowMapArray maps(settings.resolution, 1);
    const CascadeSet set = compute_cascades(settings, cascade_camera(look({0, 10, 0.01f}, {0, 0, 0}), aspect), {0, -1, 0},
                                            Aabb{{-20, -0.1f, -20}, {20, 4.0f, 20}});
    maps.render(set, DepthBias{}, [&](CascadeLayer& layer) {
        EXPECT_TRUE(layer.admit(Aabb{{0, 0, 0}, {1, 1, 1}}));
        EXPECT_TRUE(layer.admit(Aabb{{0.5f, 0, 0.5f}, {1.5f, 1, 1.5f}}));
        EXPECT_FALSE(layer.admit(Aabb{{500, 0, 0}, {501, 1, 1}})) << "outside every receiver";
    });
    ASSERT_EQ(maps.drawn(0).size(), 1u);
    const TexelRect merged = maps.drawn(0)[0];
    const TexelRect second = cascade_footprint(set.cascades[0], settings.resolution, Aabb{{0.5f, 0, 0.5f}, {1.5f, 1, 1.5f}});
    EXPECT_LE(merged.x0, second.x0);
    EXPECT_GE(merged.x1, second.x1);
    maps.render(set, DepthBias{}, [&](CascadeLayer& layer) {
        for (int i = 0; i < 20; ++i) {
            const float x = -9.0f + float(i);
            EXPECT_TRUE(layer.admit(Aabb{{x, 0, 0}, {x + 0.1f, 0.1f, 0.1f}}));
        }
    });
    ASSERT_EQ(maps.drawn(0).size(), 1u) << "twenty apart collapse into their bounding rectangle";
    const TexelRect all = maps.drawn(0)[0];
    for (int i = 0; i < 20; ++i) {
        const float x = -9.0f + float(i);
        const TexelRect r = cascade_footprint(set.cascades[0], settings.resolution, Aabb{{x, 0, 0}, {x + 0.1f, 0.1f, 0.1f}});
        EXPECT_TRUE(all.x0 <= r.x0 && all.y0 <= r.y0 && all.x1 >= r.x1 && all.y1 >= r.y1) << i;
    }
    maps.invalidate();
    ASSERT_EQ(maps.drawn(0).size(), 1u);
    EXPECT_EQ(maps.drawn(0)[0].area(), (long long)settings.resolution * settings.resolution);
}

TEST_P(ShadowGl, SkinnedDepthProgramBuildsAndShadowMapsAreMoveOnly) {
    EXPECT_TRUE(depth_.static_mesh);
    EXPECT_TRUE(depth_.skinned_mesh);
    EXPECT_NE(depth_.skinned_mesh.uniform("uPalette"), -1);
    ShadowMapArray a(256, 3);
    const GLuint texture = a.texture();
    ShadowMapArray b = std::move(a);
    EXPECT_EQ(b.texture(), texture);
    EXPECT_FALSE(a);
    ShadowMap single(128);
    EXPECT_TRUE(single);
    EXPECT_THROW(ShadowMapArray(8, 1), sinew::Error);
    EXPECT_THROW(ShadowMapArray(256, 9), sinew::Error);
    try {
        ShadowMapArray(256, 1, 20);
        ADD_FAILURE() << "20 depth bits should be refused";
    } catch (const sinew::Error& e) {
        EXPECT_STREQ(e.what(), "shadows: cascade depth of 20 bits is not 16 or 24");
    }
    EXPECT_EQ(ShadowMapArray(256, 1, 24).depth_bits(), 24);
}

INSTANTIATE_TEST_SUITE_P(Apis, ShadowGl, ::testing::Values(engine::Api::gl33, engine::Api::gles30),
                         [](const auto& info) { return std::string(engine::api_name(info.param)); });

}  // namespace
