// Headless frame time on llvmpipe for 1, 10 and 50 demo characters at 1280x720, with the CPU
// animation work and the palette upload timed separately, skinned by linear blend (dq:0) and by
// dual quaternions (dq:1) in the same run, so their ratio is measured under the same load.
//
// Each frame: every character samples its clip (its own phase), runs local-to-model and its
// palette; then the library's frame renderer draws every character (no shadows), each with one
// glUniform4fv for its palette; glFinish closes the frame so the rasterizer's threads are
// counted.
// Counters (medians with --benchmark_repetitions): frame_ms, animation_ms, upload_us,
// palette_bytes per frame, and the two shares of the frame the issue sets targets for.
#include "bench_main.hpp"

#include <sinew/animation/animator.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/renderer/frame_renderer.hpp>

#include <epoxy/gl.h>
#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <memory>
#include <vector>

namespace {

using namespace sinew;
using Clock = std::chrono::steady_clock;

struct Crowd {
    std::unique_ptr<engine::Context> context;
    animation::Model model = demo::make_character();
    engine::ShaderLibrary shaders;
    std::unique_ptr<engine::SkinnedModel> gpu;
    std::unique_ptr<renderer::FrameRenderer> frame;
    engine::Program upload_program;  // the lit program's palette, for timing the uploads alone
    std::unique_ptr<engine::RenderTarget> target;
    std::vector<animation::Animator> animators;
    std::vector<engine::ModelPalettes> palettes;
    std::vector<glm::mat4> worlds;
    std::vector<float> phases;

    Crowd(int count, animation::SkinningMethod method) {
        context = platform::create_headless_context({});
        gpu = std::make_unique<engine::SkinnedModel>(*context, model, method);
        frame = std::make_unique<renderer::FrameRenderer>(*context, shaders, renderer::ShadowSettings{.cascades = 0},
                                                          renderer::View{.clear_color = {0.5f, 0.6f, 0.7f, 1.0f}});
        upload_program = engine::build_program(shaders, context->api(), {"skinned.vert", "lit.frag", gpu->skinning_defines()});
        target = std::make_unique<engine::RenderTarget>(1280, 720);
        for (int i = 0; i < count; ++i) {
            animators.emplace_back(model);
            palettes.push_back(engine::make_palettes(model, method));
            // A grid of 10 a row, 1.2 apart, facing the camera.
            const float x = float(i % 10) * 1.2f - 5.4f, z = -float(i / 10) * 1.5f;
            worlds.push_back(glm::translate(glm::mat4(1.0f), {x, 0.0f, z}));
            phases.push_back(0.137f * float(i));
        }
    }
};

void BM_CrowdFrame(benchmark::State& state) {
    const int count = int(state.range(0));
    Crowd crowd(count, state.range(1) ? animation::SkinningMethod::dual_quaternion : animation::SkinningMethod::linear);
    engine::Camera camera;
    camera.position = {0.0f, 3.0f, 9.0f};
    camera.target = {0.0f, 0.9f, -3.0f};
    std::vector<renderer::Character> characters;
    for (int i = 0; i < count; ++i)
        characters.push_back({crowd.gpu.get(), &crowd.palettes[std::size_t(i)], crowd.worlds[std::size_t(i)]});
    float time = 0.0f;
    double animation_seconds = 0.0, upload_seconds = 0.0, frame_seconds = 0.0;
    std::size_t bytes = 0;

    for (auto _ : state) {
        const auto frame_start = Clock::now();
        time += 1.0f / 60.0f;
        const auto animation_start = Clock::now();
        for (int i = 0; i < count; ++i) {
            animation::AnimatorInput input;
            input.base = {0, time + crowd.phases[std::size_t(i)], animation::Wrap::loop};
            crowd.animators[std::size_t(i)].update(input);
            engine::compute_palettes(crowd.model, crowd.animators[std::size_t(i)].models(), crowd.palettes[std::size_t(i)]);
        }
        animation_seconds += std::chrono::duration<double>(Clock::now() - animation_start).count();

        crowd.target->bind();
        crowd.frame->render({.camera = camera, .width = 1280, .height = 720, .characters = characters});
        glFinish();
        frame_seconds += std::chrono::duration<double>(Clock::now() - frame_start).count();

        // The uploads alone, as many as the frame made, timed apart so their share is honest
        // (inside the frame they interleave with draws).
        const auto upload_start = Clock::now();
        crowd.upload_program.use();
        const GLint location = crowd.upload_program.uniform("uPalette");
        for (int i = 0; i < count; ++i)
            for (const auto& mesh : crowd.palettes[std::size_t(i)].meshes) engine::upload_palette(location, mesh);
        glFinish();
        upload_seconds += std::chrono::duration<double>(Clock::now() - upload_start).count();
        bytes = 0;
        for (const auto& p : crowd.palettes) bytes += p.bytes();
    }
    const double n = double(state.iterations());
    state.counters["frame_ms"] = frame_seconds / n * 1e3;
    state.counters["animation_ms"] = animation_seconds / n * 1e3;
    state.counters["upload_us"] = upload_seconds / n * 1e6;
    state.counters["palette_bytes"] = double(bytes);
    state.counters["upload_share_%"] = 100.0 * upload_seconds / frame_seconds;
    state.counters["animation_share_%"] = 100.0 * animation_seconds / frame_seconds;
    if (crowd.context->check_errors("bench") > 0) state.SkipWithError("GL errors");
}

BENCHMARK(BM_CrowdFrame)
    ->ArgNames({"characters", "dq"})
    ->ArgsProduct({{1, 10, 50}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

SINEW_BENCHMARK_MAIN()
