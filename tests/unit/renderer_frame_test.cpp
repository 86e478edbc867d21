// renderer::FrameRenderer on real headless contexts (both APIs): it allocates nothing per frame
// once warm, compiles each program variant once, leaves no stale depth whatever the draw list
// does, honours casts / receives / visible, renders every PCF kernel and cascade count, and
// refuses bad settings (and palettes the context cannot hold) with one line.
#include <sinew/animation/animator.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/renderer/frame_renderer.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <limits>
#include <cstdlib>
#include <new>
#include <tuple>

#include "../alloc_counter.hpp"

namespace {

using namespace sinew;

// The demo character on a ground with a box beside it, under a sun from the upper right.
struct World {
    std::unique_ptr<engine::Context> context;
    engine::ShaderLibrary shaders;
    animation::Model hero = demo::make_character();
    std::unique_ptr<engine::SkinnedModel> gpu;
    engine::ModelPalettes palettes = engine::make_palettes(hero);
    animation::Animator animator{hero};
    engine::Mesh plane, cube;
    engine::RenderTarget target;
    std::vector<renderer::StaticMesh> meshes;
    renderer::Frame frame;

    explicit World(engine::Api api) {
        engine::ContextDesc desc;
        desc.api = api;
        context = platform::create_headless_context(desc);
        gpu = std::make_unique<engine::SkinnedModel>(*context, hero);
        plane = engine::upload(engine::make_plane(8.0f));
        cube = engine::upload(engine::make_cube());
        target = engine::RenderTarget(160, 120);
        renderer::StaticMesh ground{&plane, {.color = {0.8f, 0.8f, 0.8f, 1.0f}}, glm::mat4(1.0f), {{-8, 0, -8}, {8, 0, 8}}, false};
        meshes.push_back(ground);
        meshes.push_back(box_at({1.4f, 0.5f, -0.5f}));
        frame.camera.position = {2.0f, 2.2f, 5.0f};
        frame.camera.target = {0.3f, 0.6f, 0.0f};
        frame.light.direction = glm::normalize(glm::vec3(-1.0f, -1.0f, -0.3f));
        frame.light.position = -frame.light.direction * 30.0f;
        frame.width = 160;
        frame.height = 120;
        frame.meshes = meshes;
    }
    renderer::StaticMesh box_at(glm::vec3 center) {
        renderer::StaticMesh box{&cube, {.color = {0.7f, 0.7f, 0.7f, 1.0f}},
                                 glm::translate(glm::mat4(1.0f), center), {center - 0.5f, center + 0.5f}};
        box.closed = true;
        return box;
    }
    // Poses the character at time t and returns its draw.
    renderer::Character pose(float t) {
        animation::AnimatorInput input;
        input.base = {hero.find_clip("walk"), t, animation::Wrap::loop};
        animator.update(input);
        engine::compute_palettes(hero, animator.models(), palettes);
        return {gpu.get(), &palettes, glm::mat4(1.0f), true, true, {}, animator.models()};
    }
    raster::Image draw(renderer::FrameRenderer& r) {
        target.bind();
        r.render(frame);
        return target.read();
    }
    float luminance(const raster::Image& image, glm::vec3 world) const {
        const glm::vec4 clip = frame.camera.view_projection(float(frame.width) / float(frame.height)) * glm::vec4(world, 1.0f);
        const int x = int((clip.x / clip.w * 0.5f + 0.5f) * float(frame.width));
        const int y = int((0.5f - clip.y / clip.w * 0.5f) * float(frame.height));
        EXPECT_TRUE(x >= 0 && y >= 0 && x < frame.width && y < frame.height) << "check point off screen";
        const auto* p = image.pixel(std::clamp(x, 0, frame.width - 1), std::clamp(y, 0, frame.height - 1));
        return (0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]) / 255.0f;
    }
    // Where the sun's ray through a point meets the ground.
    glm::vec3 shadow_of(glm::vec3 p) const { return p + frame.light.direction * (p.y / -frame.light.direction.y); }
    // The box's top face falls on the ground shifted by (-1, -0.3): x -0.1..0.9, z -1.3..-0.3;
    // this point is inside that and left of the box, in the camera's view past its front edge.
    static constexpr glm::vec3 box_shadow{0.4f, 0.0f, -0.6f};
    static constexpr glm::vec3 open_ground{0.3f, 0.0f, 2.0f};
};

class Renderer : public ::testing::TestWithParam<engine::Api> {};

TEST_P(Renderer, AllocatesNothingPerFrameOnceWarm) {
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 4, .resolution = 512}, {.skeleton = true});
    // The hero twice: skinned by linear blend and, beside it, by dual quaternions.
    const engine::SkinnedModel dq(*world.context, world.hero, animation::SkinningMethod::dual_quaternion);
    auto dq_palettes = engine::make_palettes(world.hero, animation::SkinningMethod::dual_quaternion);
    renderer::Character heroes[2];
    const auto pose = [&](float t) {
        heroes[0] = world.pose(t);
        engine::compute_palettes(world.hero, world.animator.models(), dq_palettes);
        heroes[1] = {&dq, &dq_palettes, glm::translate(glm::mat4(1.0f), {-1.2f, 0.0f, 0.0f})};
    };
    world.frame.characters = heroes;
    // The first frames meet every program variant and grow the footprint lists; llvmpipe also
    // JIT-compiles rasterizer variants (with LLVM, in C++) over its first ten frames or so.
    for (int i = 0; i < 15; ++i) {
        pose(float(i) / 30.0f);
        world.draw(r);
    }
    allocations = 0;
    counting = true;
    for (int i = 15; i < 35; ++i) {
        pose(float(i) / 30.0f);  // the game's part of the frame: animation, palettes
        world.target.bind();
        r.render(world.frame);
    }
    counting = false;
    EXPECT_EQ(allocations.load(), 0) << "allocations in the process over 20 warm frames";
    // The counter sees what it should: one std::vector is one allocation.
    allocations = 0;
    counting = true;
    { const std::vector<int> probe(3); }
    counting = false;
    EXPECT_EQ(allocations.load(), 1);
    EXPECT_EQ(world.context->check_errors("frames"), 0);
}

TEST_P(Renderer, CompilesEachVariantOnceAndRebuildsOnlyWhatChanged) {
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 3, .resolution = 256});
    renderer::Character hero = world.pose(0.25f);
    world.frame.characters = {&hero, 1};
    world.draw(r);
    // Static and skinned lit programs, static and skinned depth programs.
    EXPECT_EQ(r.programs_built(), 4);
    for (int i = 0; i < 5; ++i) world.draw(r);
    EXPECT_EQ(r.programs_built(), 4) << "frames after the first compile nothing";
    // The PCF radius is compiled into the lit programs: both rebuilt, the depth ones kept.
    auto settings = r.shadow_settings();
    settings.pcf_radius = 2;
    r.configure(settings);
    world.draw(r);
    EXPECT_EQ(r.programs_built(), 6);
    // Bias and lambda are uniforms and fitting: nothing to rebuild.
    settings.bias.slope = 3.0f;
    settings.lambda = 0.5f;
    r.configure(settings);
    world.draw(r);
    EXPECT_EQ(r.programs_built(), 6);
    // The cascade tint is a define.
    r.set_view({.cascade_tint = true});
    world.draw(r);
    EXPECT_EQ(r.programs_built(), 8);
    // A new count reallocates the maps and rebuilds the lit programs for it.
    settings.cascades = 5;
    r.configure(settings);
    world.draw(r);
    EXPECT_EQ(r.programs_built(), 10);
    EXPECT_EQ(r.shadow_maps()->layers(), 5);
    EXPECT_EQ(r.cascades().count, 5);
    // A character skinned by dual quaternions: its own lit and depth programs, once.
    const engine::SkinnedModel dq(*world.context, world.hero, animation::SkinningMethod::dual_quaternion);
    auto dq_palettes = engine::make_palettes(world.hero, animation::SkinningMethod::dual_quaternion);
    engine::compute_palettes(world.hero, world.animator.models(), dq_palettes);
    const renderer::Character both[] = {hero, {&dq, &dq_palettes}};
    world.frame.characters = both;
    world.draw(r);
    EXPECT_EQ(r.programs_built(), 12);
    world.draw(r);
    EXPECT_EQ(r.programs_built(), 12);
    EXPECT_EQ(world.context->check_errors("rebuilds"), 0);
}

TEST_P(Renderer, LeavesNoStaleDepthWhenCastersMoveOrGo) {
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 2, .resolution = 256});
    // A box far from the first: each frame's layers must equal a fresh renderer's given the
    // same draws, although this one clears only the last frame's footprints.
    const std::vector<std::vector<renderer::StaticMesh>> frames = {
        {world.meshes[0], world.meshes[1]},
        {world.meshes[0], world.box_at({-2.5f, 0.5f, -3.0f})},
        {world.meshes[0]},
        {world.meshes[0], world.box_at({0.5f, 1.5f, 1.0f}), world.box_at({-1.0f, 0.5f, -6.0f})},
    };
    for (std::size_t k = 0; k < frames.size(); ++k) {
        world.frame.meshes = frames[k];
        world.draw(r);
        renderer::FrameRenderer fresh(*world.context, world.shaders, {.cascades = 2, .resolution = 256});
        world.draw(fresh);
        const raster::Image a = r.shadow_maps_image(256), b = fresh.shadow_maps_image(256);
        ASSERT_EQ(a.rgba.size(), b.rgba.size());
        std::size_t differing = 0;
        for (std::size_t i = 0; i < a.rgba.size(); ++i) differing += a.rgba[i] != b.rgba[i];
        EXPECT_EQ(differing, 0u) << "frame " << k << ": the layers hold depth a full clear would not";
    }
    // With only the ground, which does not cast, every layer is empty (far, white).
    world.frame.meshes = frames[2];
    world.draw(r);
    const raster::Image empty = r.shadow_maps_image(64);
    std::size_t dark = 0;
    for (int y = 0; y < empty.height; ++y)
        for (int x = 0; x < 64; ++x) dark += empty.pixel(x, y)[0] < 250;
    EXPECT_EQ(dark, 0u);
    EXPECT_EQ(world.context->check_errors("stale depth"), 0);
}

TEST_P(Renderer, CastsAndReceivesAreHonoured) {
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 2, .resolution = 1024});
    const glm::vec3 in_shadow = World::box_shadow, open = World::open_ground;
    const raster::Image both = world.draw(r);
    EXPECT_LT(world.luminance(both, in_shadow), world.luminance(both, open) - 0.15f) << "the box shadows the ground";

    world.meshes[1].casts = false;
    world.frame.meshes = world.meshes;
    const raster::Image no_cast = world.draw(r);
    EXPECT_NEAR(world.luminance(no_cast, in_shadow), world.luminance(no_cast, open), 0.03f) << "a box that does not cast";

    world.meshes[1].casts = true;
    world.meshes[0].receives = false;
    world.frame.meshes = world.meshes;
    const raster::Image no_receive = world.draw(r);
    EXPECT_NEAR(world.luminance(no_receive, in_shadow), world.luminance(no_receive, open), 0.03f)
        << "a ground that does not receive";

    // A box the game shades itself: it still casts, and the lit pass leaves it out (the ground
    // shows where its top face would be).
    world.meshes[0].receives = true;
    world.meshes[1].visible = false;
    world.frame.meshes = world.meshes;
    const raster::Image unseen = world.draw(r);
    EXPECT_LT(world.luminance(unseen, in_shadow), world.luminance(unseen, open) - 0.15f) << "an invisible box casts";
    const glm::vec3 box_top(1.4f, 1.0f, -0.5f);
    EXPECT_GT(std::abs(world.luminance(both, box_top) - world.luminance(unseen, box_top)), 0.05f) << "the box is not drawn";
    const raster::Image no_box = [&] {
        world.meshes[1].casts = false;
        world.frame.meshes = world.meshes;
        return world.draw(r);
    }();
    EXPECT_NEAR(world.luminance(unseen, box_top), world.luminance(no_box, box_top), 0.01f)
        << "where the box would be drawn, the frame is as if it were not there (it casts no shadow onto that point)";
    EXPECT_EQ(world.context->check_errors("casts and receives"), 0);
}

TEST_P(Renderer, TheCharacterShadowsTheGround) {
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 4, .resolution = 1024});
    world.frame.meshes = {world.meshes.data(), 1};  // the ground alone
    renderer::Character hero = world.pose(0.4f);
    world.frame.characters = {&hero, 1};
    const raster::Image image = world.draw(r);
    const glm::vec3 chest = glm::vec3(world.animator.models()[std::size_t(world.hero.skeleton.find("chest"))][3]);
    EXPECT_LT(world.luminance(image, world.shadow_of(chest)), world.luminance(image, {-1.0f, 0.0f, 2.0f}) - 0.15f);
    // Four cascades, and the character was drawn into the nearest.
    ASSERT_EQ(r.cascade_stats().size(), 4u);
    EXPECT_GT(r.cascade_stats()[0].draws, 0);
    EXPECT_EQ(world.context->check_errors("character shadow"), 0);
}

// Pixels whose channels differ by more than 4/255 (the golden threshold), and the largest
// difference, between two frames of the same size.
std::pair<double, double> frame_difference(const raster::Image& a, const raster::Image& b) {
    std::size_t failing = 0;
    int most = 0;
    for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
        int d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgba[i + std::size_t(c)]) - int(b.rgba[i + std::size_t(c)])));
        failing += d > 4;
        most = std::max(most, d);
    }
    return {100.0 * double(failing) / double(a.rgba.size() / 4), most / 255.0};
}

// A receiver no caster's shadow reaches is drawn without the shadow lookups, and the frame is
// the same to the bit. The ground in 8 x 8 tiles of 2 m under the sun from the upper right; a
// pillar behind the box throws its shadow 4 m along -x, over tiles no caster stands on, so a
// test that misplaced shadows would leave some out (and change pixels).
TEST_P(Renderer, ReceiversNoShadowReachesSkipTheLookupsAndLookTheSame) {
    World world(GetParam());
    std::vector<engine::Mesh> tiles;
    tiles.reserve(64);
    renderer::StaticMesh pillar = world.box_at({3.0f, 2.0f, -3.0f});
    pillar.world = glm::scale(pillar.world, {0.4f, 4.0f, 0.4f});
    pillar.bounds = {{2.8f, 0.0f, -3.2f}, {3.2f, 4.0f, -2.8f}};
    std::vector<renderer::StaticMesh> meshes{world.meshes[1], pillar};  // the casters first, nearest
    for (int z = 0; z < 8; ++z)
        for (int x = 0; x < 8; ++x) {
            const engine::MeshData tile = engine::make_plane_tile(8.0f, 1.0f, {8, 8}, {x, z});
            tiles.push_back(engine::upload(tile));
            renderer::StaticMesh ground{&tiles.back(), {.color = {0.8f, 0.8f, 0.8f, 1.0f}}, glm::mat4(1.0f), {}, false};
            for (const auto& v : tile.vertices) ground.bounds.add(v.position);
            meshes.push_back(ground);
        }
    // With it in the list culling is off: a caster without a box may reach anything. It lies
    // far outside every light box and the lit pass leaves it out, so it changes no pixel.
    renderer::StaticMesh anywhere{&world.cube, {}, glm::translate(glm::mat4(1.0f), glm::vec3(500.0f)), {}};
    anywhere.visible = false;
    renderer::Character hero = world.pose(0.4f);
    world.frame.characters = {&hero, 1};
    const glm::vec3 pillar_shadow = world.shadow_of({3.0f, 3.5f, -3.0f});  // x -0.5: two tiles from its foot
    for (const int pcf : {1, 0}) {
        renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 4, .resolution = 1024, .pcf_radius = pcf});
        world.frame.meshes = meshes;
        const raster::Image culled = world.draw(r);
        // Most of the 64 tiles; the casters cast onto themselves, so they keep theirs.
        EXPECT_GT(r.unshadowed_receivers(), 40) << "PCF " << pcf;
        EXPECT_LT(r.unshadowed_receivers(), 64) << "PCF " << pcf;
        EXPECT_LT(world.luminance(culled, World::box_shadow), world.luminance(culled, World::open_ground) - 0.15f);
        EXPECT_LT(world.luminance(culled, pillar_shadow), world.luminance(culled, World::open_ground) - 0.15f);
        std::vector<renderer::StaticMesh> all = meshes;
        all.push_back(anywhere);
        world.frame.meshes = all;
        const raster::Image looked_up = world.draw(r);
        EXPECT_EQ(r.unshadowed_receivers(), 0);
        EXPECT_EQ(frame_difference(culled, looked_up).second, 0.0) << "PCF " << pcf << ": the same pixels";
        // The cascade tint shows every receiver's cascade: every lookup stays.
        r.set_view({.cascade_tint = true});
        world.frame.meshes = meshes;
        world.draw(r);
        EXPECT_EQ(r.unshadowed_receivers(), 0);
    }
    EXPECT_EQ(world.context->check_errors("receiver culling"), 0);
}

// Far cascades kept between frames: drawn again only when due, when a caster in them moved or
// when the camera took the slice out of the kept map; the frames match uncached ones within
// the golden thresholds (0.5% of pixels past 4/255, none past 0.25) while the camera creeps.
TEST_P(Renderer, CachedFarCascadesMatchAndRedrawWhenTheirCastersMove) {
    World world(GetParam());
    // A box far out, in the last cascade's slice, that moves later.
    world.meshes.push_back(world.box_at({-6.0f, 0.5f, -7.0f}));
    world.frame.meshes = world.meshes;
    world.frame.scene_bounds = {{-8.0f, 0.0f, -8.0f}, {8.0f, 3.0f, 8.0f}};
    world.frame.camera.far_plane = 16.0f;
    // The golden frames' size.
    world.target = engine::RenderTarget(320, 240);
    world.frame.width = 320;
    world.frame.height = 240;
    renderer::ShadowSettings plain{.cascades = 4, .resolution = 1024, .pcf_radius = 1};
    renderer::ShadowSettings cached = plain;
    cached.cache_interval = 6;
    renderer::FrameRenderer a(*world.context, world.shaders, plain), b(*world.context, world.shaders, cached);
    // The character holds still: a moving one redraws every cascade its shadow reaches.
    renderer::Character hero = world.pose(0.3f);
    world.frame.characters = {&hero, 1};
    const glm::vec3 start = world.frame.camera.position;
    int kept = 0;
    double worst_percent = 0, worst_max = 0;
    for (int frame = 0; frame < 12; ++frame) {
        // The camera creeps sideways, less than the cache margin over the interval.
        world.frame.camera.position = start + glm::vec3(0.004f * float(frame), 0.0f, 0.0f);
        if (frame == 9) {  // the far box moves: its cascade is drawn again at once
            world.meshes.back() = world.box_at({-5.5f, 0.5f, -7.0f});
            world.frame.meshes = world.meshes;
        }
        const raster::Image uncached = world.draw(a);
        const raster::Image image = world.draw(b);
        const auto [percent, most] = frame_difference(uncached, image);
        worst_percent = std::max(worst_percent, percent);
        worst_max = std::max(worst_max, most);
        const auto stats = b.cascade_stats();
        ASSERT_EQ(stats.size(), 4u);
        EXPECT_TRUE(stats[0].rendered) << "the near cascade, every frame (" << frame << ")";
        if (frame == 0 || frame == 6) {
            EXPECT_TRUE(stats[3].rendered) << "first frame and when due: " << frame;
        }
        if (frame == 9) {
            EXPECT_TRUE(stats[3].rendered) << "its caster moved";
        }
        if (frame == 10) {
            EXPECT_FALSE(stats[3].rendered) << "kept again after the move";
        }
        for (int i = 1; i < 4; ++i) kept += stats[std::size_t(i)].rendered ? 0 : 1;
        // The plain renderer draws every cascade every frame.
        for (const auto& s : a.cascade_stats()) EXPECT_TRUE(s.rendered);
    }
    EXPECT_GE(kept, 24) << "far cascade frames kept of 33";
    EXPECT_LE(worst_percent, 0.5);
    EXPECT_LE(worst_max, 0.25);
    std::printf("cached far cascades: %d of 33 far cascade frames kept; worst frame %.3f%% pixels past 4/255, max %.3f\n",
                kept, worst_percent, worst_max);
    // A turned light draws everything again.
    world.frame.light.direction = glm::normalize(glm::vec3(-1.0f, -1.2f, -0.3f));
    world.draw(b);
    for (const auto& s : b.cascade_stats()) EXPECT_TRUE(s.rendered);
    EXPECT_EQ(world.context->check_errors("cached cascades"), 0);
}

// PCSS: the box and the character still shadow the ground where they should, the open ground
// stays lit, and the penumbra of what is high above the ground (the head's shadow) is wider
// than the 3x3 PCF kernel's.
TEST_P(Renderer, PcssKeepsShadowsInPlaceAndSoftensWithDistance) {
    World world(GetParam());
    world.target = engine::RenderTarget(640, 480);
    world.frame.width = 640;
    world.frame.height = 480;
    renderer::FrameRenderer pcf(*world.context, world.shaders, {.cascades = 4, .resolution = 1024, .pcf_radius = 1});
    renderer::FrameRenderer pcss(*world.context, world.shaders,
                                 {.cascades = 4, .resolution = 1024, .pcss_light_size = 0.05f});
    renderer::Character hero = world.pose(0.4f);
    world.frame.characters = {&hero, 1};
    const raster::Image hard = world.draw(pcf);
    const raster::Image soft = world.draw(pcss);
    std::filesystem::create_directories(SINEW_TEST_OUT);
    for (const auto& [name, image] : {std::pair{"pcf3x3", &hard}, std::pair{"pcss", &soft}})
        engine::save_image(*image, std::filesystem::path(SINEW_TEST_OUT) /
                                       (std::string("renderer_") + name + "_" + std::string(engine::api_name(GetParam())) + ".png"));
    const glm::vec3 chest = glm::vec3(world.animator.models()[std::size_t(world.hero.skeleton.find("chest"))][3]);
    for (const raster::Image* image : {&hard, &soft}) {
        EXPECT_LT(world.luminance(*image, World::box_shadow), world.luminance(*image, World::open_ground) - 0.15f);
        EXPECT_LT(world.luminance(*image, world.shadow_of(chest)), world.luminance(*image, World::open_ground) - 0.1f);
    }
    EXPECT_NEAR(world.luminance(soft, World::open_ground), world.luminance(hard, World::open_ground), 0.02f);
    // The partly lit ground samples along a line across a shadow.
    const auto penumbra = [&](const raster::Image& image, glm::vec3 a, glm::vec3 b) {
        const float lit = world.luminance(image, World::open_ground), dark = world.luminance(image, World::box_shadow);
        int partial = 0;
        for (int k = 0; k <= 200; ++k) {
            const float l = world.luminance(image, glm::mix(a, b, float(k) / 200.0f));
            partial += l > dark + 0.1f * (lit - dark) && l < lit - 0.1f * (lit - dark);
        }
        return partial;
    };
    // Across the shadow of the head, 1.6 above the ground: a wide penumbra under PCSS.
    const glm::vec3 head = world.shadow_of(glm::vec3(world.animator.models()[std::size_t(world.hero.skeleton.find("head"))][3]));
    const glm::vec3 top_a = head + glm::vec3(0.0f, 0.0f, -0.35f), top_b = head + glm::vec3(0.0f, 0.0f, 0.35f);
    const int soft_top = penumbra(soft, top_a, top_b), hard_top = penumbra(hard, top_a, top_b);
    EXPECT_GT(soft_top, hard_top + 2) << "PCSS penumbra " << soft_top << " vs PCF " << hard_top;
    std::printf("penumbra samples across the head's shadow: PCSS %d, PCF 3x3 %d\n", soft_top, hard_top);
    EXPECT_EQ(world.context->check_errors("pcss"), 0);
}

// --show texel-density: each pixel tinted by shadow texels per screen pixel (red few, blue many).
TEST_P(Renderer, TexelDensityTintsNearAndFarApart) {
    World world(GetParam());
    world.frame.camera.far_plane = 14.0f;
    // One cascade: its texels are the same size everywhere, a pixel's footprint grows with
    // distance (and with the grazing angle), so texels per pixel rise away from the camera.
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 1, .resolution = 256}, {.texel_density = true});
    const raster::Image image = world.draw(r);
    const auto hue = [&](glm::vec3 p) {
        const glm::vec4 clip = world.frame.camera.view_projection(160.0f / 120.0f) * glm::vec4(p, 1.0f);
        const int x = std::clamp(int((clip.x / clip.w * 0.5f + 0.5f) * 160.0f), 0, 159);
        const int y = std::clamp(int((0.5f - clip.y / clip.w * 0.5f) * 120.0f), 0, 119);
        const auto* px = image.pixel(x, y);
        return float(px[2]) - float(px[0]);  // blue minus red
    };
    EXPECT_GT(hue({-1.0f, 0.0f, -4.0f}), hue({0.3f, 0.0f, 3.5f}) + 30.0f);
    r.set_view({});
    const raster::Image lit = world.draw(r);
    EXPECT_NE(lit.rgba, image.rgba);
    EXPECT_EQ(world.context->check_errors("texel density"), 0);
}

TEST_P(Renderer, RefusesBadSettingsAndKeepsTheOldOnes) {
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 2, .resolution = 256});
    const auto expect_refused = [&](renderer::ShadowSettings bad, const char* what) {
        try {
            r.configure(bad);
            ADD_FAILURE() << "accepted " << what;
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
        EXPECT_EQ(r.shadow_settings().cascades, 2) << what;
    };
    expect_refused({.cascades = 9}, "9 cascades");
    expect_refused({.cascades = -1}, "-1 cascades");
    expect_refused({.cascades = 2, .lambda = 1.5f}, "lambda 1.5");
    expect_refused({.cascades = 2, .resolution = 8}, "resolution 8");
    expect_refused({.cascades = 2, .pcf_radius = 6}, "PCF radius 6");
    expect_refused({.cascades = 2, .cache_interval = 0}, "cache interval 0");
    expect_refused({.cascades = 2, .cache_interval = -3}, "cache interval -3");
    expect_refused({.cascades = 2, .cache_interval = 4, .cache_margin = 1.5f}, "cache margin 1.5");
    expect_refused({.cascades = 2, .pcss_light_size = -0.1f}, "PCSS light size -0.1");
    expect_refused({.cascades = 2, .pcss_light_size = std::numeric_limits<float>::infinity()}, "PCSS light size inf");
    expect_refused({.cascades = 2, .pcss_light_size = std::numeric_limits<float>::quiet_NaN()}, "PCSS light size NaN");
    EXPECT_THROW(renderer::FrameRenderer(*world.context, world.shaders, {.cascades = 2, .blend_band = 0.9f}), Error);
    world.draw(r);
    EXPECT_EQ(world.context->check_errors("bad settings"), 0);
}

TEST_P(Renderer, ClosedStaticMeshesCullTheirBackFacesInTheLitPass) {
    // Seen from outside, culling the back faces of a closed box changes no pixel; from inside,
    // where only back faces face the camera, the box is gone and the sky shows. An open box
    // shows its inside. Without shadows, since closed also culls the depth draws, which may
    // move a shadow edge's pixel.
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 0});
    const raster::Image closed = world.draw(r);
    world.meshes[1].closed = false;
    world.frame.meshes = world.meshes;
    const raster::Image open = world.draw(r);
    int differ = 0;
    for (std::size_t i = 0; i < closed.rgba.size(); ++i) differ += closed.rgba[i] != open.rgba[i];
    EXPECT_EQ(differ, 0) << "from outside the two draws are the same";

    world.frame.camera.position = {1.4f, 0.5f, -0.5f};  // the box's centre
    world.frame.camera.target = {1.4f, 0.5f, -3.0f};
    world.frame.camera.near_plane = 0.05f;
    const glm::vec4 sky = renderer::View{}.clear_color;
    auto centre_is_sky = [&](const raster::Image& image) {
        const auto* p = image.pixel(world.frame.width / 2, world.frame.height / 2);
        return std::abs(p[0] - sky.r * 255.0f) < 2.0f && std::abs(p[1] - sky.g * 255.0f) < 2.0f &&
               std::abs(p[2] - sky.b * 255.0f) < 2.0f;
    };
    EXPECT_FALSE(centre_is_sky(world.draw(r))) << "an open box shows its inside";
    world.meshes[1].closed = true;
    world.frame.meshes = world.meshes;
    EXPECT_TRUE(centre_is_sky(world.draw(r))) << "a closed box seen from inside culls every face";
    EXPECT_FALSE(glIsEnabled(GL_CULL_FACE)) << "the lit pass leaves face culling off";
    EXPECT_EQ(world.context->check_errors("closed meshes"), 0);
}

TEST_P(Renderer, WithoutShadowsDrawsTheLitFrameAlone) {
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 0});
    EXPECT_FALSE(r.has_shadows());
    const raster::Image image = world.draw(r);
    EXPECT_NEAR(world.luminance(image, World::box_shadow), world.luminance(image, World::open_ground), 0.03f);
    EXPECT_THROW(r.shadow_maps_image(64), Error);
    EXPECT_EQ(r.programs_built(), 1);
}

}  // namespace

namespace {

// PCF radii 2..5 (the kernel compiled into the lit programs) and 5..8 cascades on the GPU: each
// compiles, draws without a GL error, and the box still shadows the ground.
TEST_P(Renderer, EveryKernelAndCascadeCountRendersItsShadow) {
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 4, .resolution = 512});
    for (const auto& [cascades, pcf] : {std::pair{4, 2}, std::pair{4, 3}, std::pair{4, 4}, std::pair{4, 5},
                                        std::pair{5, 0}, std::pair{6, 1}, std::pair{7, 0}, std::pair{8, 5}}) {
        auto settings = r.shadow_settings();
        settings.cascades = cascades;
        settings.pcf_radius = pcf;
        r.configure(settings);
        const raster::Image image = world.draw(r);
        EXPECT_EQ(r.cascades().count, cascades);
        EXPECT_EQ(r.shadow_maps()->layers(), cascades);
        EXPECT_LT(world.luminance(image, World::box_shadow), world.luminance(image, World::open_ground) - 0.15f)
            << cascades << " cascades, PCF radius " << pcf;
        EXPECT_EQ(world.context->check_errors("cascades " + std::to_string(cascades) + " pcf " + std::to_string(pcf)), 0);
    }
}

// The cascade array's depth follows the kernel (shadows::cascade_depth_bits_for): 16 bits for the
// one-tap kernel, 24 for PCF 1 and up and PCSS, reallocated when configure() crosses between them.
// On desktop GL the texture itself says its depth size (GLES 3.0 cannot ask).
TEST_P(Renderer, TheCascadeDepthFollowsTheKernel) {
    World world(GetParam());
    renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = 2, .resolution = 256});
    const auto texture_bits = [&] {
        GLint bits = 0;
        glBindTexture(GL_TEXTURE_2D_ARRAY, r.shadow_maps()->texture());
        glGetTexLevelParameteriv(GL_TEXTURE_2D_ARRAY, 0, GL_TEXTURE_DEPTH_SIZE, &bits);
        glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
        return int(bits);
    };
    const bool can_ask = GetParam() == engine::Api::gl33;
    for (const auto& [pcf, pcss, bits] : {std::tuple{0, 0.0f, 16}, std::tuple{1, 0.0f, 24}, std::tuple{3, 0.0f, 24},
                                          std::tuple{0, 0.02f, 24}, std::tuple{0, 0.0f, 16}}) {
        auto settings = r.shadow_settings();
        settings.pcf_radius = pcf;
        settings.pcss_light_size = pcss;
        r.configure(settings);
        EXPECT_EQ(r.shadow_maps()->depth_bits(), bits) << "PCF " << pcf << ", PCSS " << pcss;
        if (can_ask) {
            EXPECT_EQ(texture_bits(), bits) << "PCF " << pcf << ", PCSS " << pcss;
        }
        const raster::Image image = world.draw(r);
        EXPECT_LT(world.luminance(image, World::box_shadow), world.luminance(image, World::open_ground) - 0.15f)
            << "PCF " << pcf << ", PCSS " << pcss;
    }
    EXPECT_EQ(world.context->check_errors("depth bits"), 0);
}

// A mesh whose palette does not fit one draw of this context is refused at creation, with one
// line that says what to do (the importer splits meshes to a palette limit). Dual quaternions
// take the same 3 vec4 a joint: the same limit, and a palette at the limit builds the lit and
// the depth programs of either method.
TEST_P(Renderer, APaletteTooLargeForTheContextIsOneError) {
    World world(GetParam());
    const int capacity = engine::palette_capacity();
    ASSERT_GT(capacity, 16);
    animation::Model model;
    model.source = "too_many_joints";
    model.skeleton = animation::Skeleton({"root"}, {animation::Skeleton::no_parent}, {animation::Transform{}});
    animation::SkinnedMesh mesh;
    mesh.name = "wide";
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.normals.assign(3, {0, 0, 1});
    mesh.uvs.assign(3, {0, 0});
    mesh.joint_slots.assign(3, {0, 0, 0, 0});
    mesh.weights.assign(3, {1, 0, 0, 0});
    mesh.indices = {0, 1, 2};
    mesh.joints.assign(std::size_t(capacity) + 1, 0);
    mesh.inverse_bind.assign(std::size_t(capacity) + 1, glm::mat4(1.0f));
    model.meshes.push_back(mesh);
    for (const auto method : {animation::SkinningMethod::linear, animation::SkinningMethod::dual_quaternion}) {
        try {
            const engine::SkinnedModel gpu(*world.context, model, method);
            ADD_FAILURE() << "a palette of " << capacity + 1 << " joints was accepted";
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("too_many_joints: a mesh needs " + std::to_string(capacity + 1) + " joints in one draw"),
                      std::string::npos)
                << what;
            EXPECT_NE(what.find("palette limit"), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos);
        }
    }
    // One joint fewer fits, and draws by either method, with the lit program at its largest
    // (every cascade) and without shadows: the reserve palette_capacity() leaves covers the
    // program's other uniforms.
    model.meshes[0].joints.pop_back();
    model.meshes[0].inverse_bind.pop_back();
    for (const int cascades : {0, shadows::max_cascades})
    for (const auto method : {animation::SkinningMethod::linear, animation::SkinningMethod::dual_quaternion}) {
        SCOPED_TRACE(std::to_string(cascades) + " cascades");
        renderer::FrameRenderer r(*world.context, world.shaders, {.cascades = cascades});
        std::unique_ptr<engine::SkinnedModel> gpu;
        ASSERT_NO_THROW(gpu = std::make_unique<engine::SkinnedModel>(*world.context, model, method));
        auto palettes = engine::make_palettes(model, method);
        const glm::mat4 joint(1.0f);
        engine::compute_palettes(model, {&joint, 1}, palettes);
        const renderer::Character character{gpu.get(), &palettes};
        renderer::Frame frame = world.frame;
        frame.characters = {&character, 1};
        world.target.bind();
        EXPECT_NO_THROW(r.render(frame));
    }
    EXPECT_EQ(world.context->check_errors("palette capacity"), 0);
}

INSTANTIATE_TEST_SUITE_P(Apis, Renderer, ::testing::Values(engine::Api::gl33, engine::Api::gles30),
                         [](const auto& info) { return std::string(engine::api_name(info.param)); });

}  // namespace
