// renderer::FrameRenderer on real headless contexts (both APIs): it allocates nothing per frame
// once warm, compiles each program variant once, leaves no stale depth whatever the draw list
// does, honours casts / receives / visible, renders every PCF kernel and cascade count, and
// refuses bad settings (and palettes the context cannot hold) with one line.
#include <sinew/animation/animator.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/renderer/frame_renderer.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

// Every allocation of the process goes through these; the tests count them over a window.
// (GCC warns on free() in a replaced operator delete, which is what it must call.)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> allocations{0};
std::atomic<bool> counting{false};
void count_allocation() {
    if (counting.load()) ++allocations;
}
}  // namespace

void* operator new(std::size_t size) {
    count_allocation();
    if (void* p = std::malloc(size ? size : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
    count_allocation();
    const std::size_t a = std::max(std::size_t(align), sizeof(void*));
    if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
// The nothrow forms too (LLVM uses them), so that every block comes from malloc and every
// delete below frees what it should (AddressSanitizer checks the pairing).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
    count_allocation();
    return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
    count_allocation();
    const std::size_t a = std::max(std::size_t(align), sizeof(void*));
    return std::aligned_alloc(a, (size + a - 1) / a * a);
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t& tag) noexcept {
    return operator new(size, align, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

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
    renderer::Character hero = world.pose(0.0f);
    world.frame.characters = {&hero, 1};
    // The first frames meet every program variant and grow the footprint lists; llvmpipe also
    // JIT-compiles rasterizer variants (with LLVM, in C++) over its first ten frames or so.
    for (int i = 0; i < 15; ++i) {
        hero = world.pose(float(i) / 30.0f);
        world.draw(r);
    }
    allocations = 0;
    counting = true;
    for (int i = 15; i < 35; ++i) {
        hero = world.pose(float(i) / 30.0f);  // the game's part of the frame: animation, palettes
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
    EXPECT_THROW(renderer::FrameRenderer(*world.context, world.shaders, {.cascades = 2, .blend_band = 0.9f}), Error);
    world.draw(r);
    EXPECT_EQ(world.context->check_errors("bad settings"), 0);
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

// A mesh whose palette does not fit one draw of this context is refused at creation, with one
// line that says what to do (the importer splits meshes to a palette limit).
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
    try {
        const engine::SkinnedModel gpu(*world.context, model);
        ADD_FAILURE() << "a palette of " << capacity + 1 << " joints was accepted";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("too_many_joints: a mesh needs " + std::to_string(capacity + 1) + " joints in one draw"),
                  std::string::npos)
            << what;
        EXPECT_NE(what.find("palette limit"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos);
    }
    // One joint fewer fits.
    model.meshes[0].joints.pop_back();
    model.meshes[0].inverse_bind.pop_back();
    EXPECT_NO_THROW(engine::SkinnedModel(*world.context, model));
    EXPECT_EQ(world.context->check_errors("palette capacity"), 0);
}

INSTANTIATE_TEST_SUITE_P(Apis, Renderer, ::testing::Values(engine::Api::gl33, engine::Api::gles30),
                         [](const auto& info) { return std::string(engine::api_name(info.param)); });

}  // namespace
