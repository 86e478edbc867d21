// Frame time of the demo scene (the walking character and its six box casters on the long
// ground) at 1280x720 on llvmpipe: without shadows and with a shadow variant, each frame closed
// by glFinish. One iteration renders one frame of each, interleaved, so the ratio compares like
// with like on a noisy machine.
//
//   BM_ShadowCost/V     the walk in place (camera still): V 0 one map of 2048 and 4 cascades
//                       of 2048 with the single hardware tap, 1 the same with PCF radius 1
//                       (3x3), 2 PCF 1 with far cascades cached (every 8 frames), 3 PCSS
//   BM_MotionWalk/C     the demo walking with its root motion, the camera following: 4
//                       cascades, PCF 1, C 0 uncached, 1 far cascades cached every 8 frames;
//                       how often each far cascade was drawn (cN_drawn, a fraction of frames)
//
// Also the draws and triangles each cascade took (culling keeps a caster out of the cascades it
// does not touch) and the receivers drawn without the lookups (unshadowed: ground tiles no
// caster's shadow reaches). The _x ratios are wall time; the _cpu_x ones the process's CPU
// time (every thread, llvmpipe's rasterizer threads too) per frame against the unshadowed
// frame's: the work itself, which moves far less than wall time when other jobs share the
// cores (a frame that waits for a descheduled rasterizer thread pays in wall time only);
// none_cpu_ms and cascades4_cpu_ms are those CPU times per frame.
#include "bench_main.hpp"
#include "scene.hpp"

#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/platform/context.hpp>

#include <epoxy/gl.h>
#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>

namespace {

using namespace sinew;
using Clock = std::chrono::steady_clock;

viewer::SceneOptions demo_scene(int cascades, int pcf_radius) {
    viewer::SceneOptions o;
    o.clip = "walk";
    o.casters = true;
    o.cascades = cascades;
    o.shadow_size = 2048;
    o.pcf_radius = pcf_radius;
    return o;
}

struct Timed {
    viewer::Scene* scene;
    double seconds = 0;
    double cpu_seconds = 0;  // every thread of the process: llvmpipe's rasterizer threads too
};

double process_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

// One frame of each scene per iteration, interleaved; times per scene.
template <std::size_t N>
void run_frames(benchmark::State& state, std::array<Timed, N>& scenes, float fps, std::array<int, 8>* drawn = nullptr) {
    engine::RenderTarget target(1280, 720);
    float time = 0.0f;
    for (auto _ : state) {
        time += 1.0f / fps;
        for (Timed& t : scenes) {
            const auto start = Clock::now();
            const double cpu_start = process_cpu_seconds();
            target.bind();
            t.scene->draw(time, 1280, 720);
            glFinish();
            t.seconds += std::chrono::duration<double>(Clock::now() - start).count();
            t.cpu_seconds += process_cpu_seconds() - cpu_start;
        }
        if (drawn) {
            const auto stats = scenes.back().scene->renderer().cascade_stats();
            for (std::size_t i = 0; i < stats.size(); ++i) (*drawn)[i] += stats[i].rendered ? 1 : 0;
        }
    }
}

void cascade_counters(benchmark::State& state, const viewer::Scene& scene) {
    const auto stats = scene.renderer().cascade_stats();
    for (std::size_t i = 0; i < stats.size(); ++i) {
        state.counters["c" + std::to_string(i) + "_draws"] = stats[i].draws;
        state.counters["c" + std::to_string(i) + "_tris"] = double(stats[i].triangles);
    }
    state.counters["unshadowed"] = scene.renderer().unshadowed_receivers();
}

void BM_ShadowCost(benchmark::State& state) {
    auto context = platform::create_headless_context({});
    const engine::ShaderLibrary shaders;
    const int variant = int(state.range(0));
    viewer::SceneOptions options = demo_scene(4, variant == 0 ? 0 : 1);
    if (variant == 2) options.shadow_cache = 8;
    if (variant == 3) options.pcss_light_size = 0.02f;
    viewer::Scene none(*context, shaders, demo_scene(0, 0));
    viewer::Scene single(*context, shaders, demo_scene(1, options.pcf_radius));
    viewer::Scene cascades(*context, shaders, options);
    std::array<Timed, 3> scenes{{{&none}, {&single}, {&cascades}}};
    run_frames(state, scenes, 60.0f);
    const double n = double(state.iterations());
    state.counters["none_ms"] = scenes[0].seconds / n * 1e3;
    state.counters["one_map_ms"] = scenes[1].seconds / n * 1e3;
    state.counters["cascades4_ms"] = scenes[2].seconds / n * 1e3;
    state.counters["none_cpu_ms"] = scenes[0].cpu_seconds / n * 1e3;
    state.counters["cascades4_cpu_ms"] = scenes[2].cpu_seconds / n * 1e3;
    state.counters["one_map_x"] = scenes[1].seconds / scenes[0].seconds;
    state.counters["cascades4_x"] = scenes[2].seconds / scenes[0].seconds;
    state.counters["one_map_cpu_x"] = scenes[1].cpu_seconds / scenes[0].cpu_seconds;
    state.counters["cascades4_cpu_x"] = scenes[2].cpu_seconds / scenes[0].cpu_seconds;
    cascade_counters(state, cascades);
    if (context->check_errors("bench_shadows") > 0) state.SkipWithError("GL errors");
}

void BM_MotionWalk(benchmark::State& state) {
    auto context = platform::create_headless_context({});
    const engine::ShaderLibrary shaders;
    viewer::SceneOptions none_options = demo_scene(0, 0), options = demo_scene(4, 1);
    none_options.motion = options.motion = true;
    if (state.range(0) == 1) options.shadow_cache = 8;
    viewer::Scene none(*context, shaders, none_options);
    viewer::Scene shadowed(*context, shaders, options);
    std::array<Timed, 2> scenes{{{&none}, {&shadowed}}};
    std::array<int, 8> drawn{};
    run_frames(state, scenes, 30.0f, &drawn);
    const double n = double(state.iterations());
    state.counters["none_ms"] = scenes[0].seconds / n * 1e3;
    state.counters["cascades4_ms"] = scenes[1].seconds / n * 1e3;
    state.counters["cascades4_x"] = scenes[1].seconds / scenes[0].seconds;
    state.counters["none_cpu_ms"] = scenes[0].cpu_seconds / n * 1e3;
    state.counters["cascades4_cpu_ms"] = scenes[1].cpu_seconds / n * 1e3;
    state.counters["cascades4_cpu_x"] = scenes[1].cpu_seconds / scenes[0].cpu_seconds;
    for (int i = 1; i < 4; ++i) state.counters["c" + std::to_string(i) + "_drawn"] = double(drawn[std::size_t(i)]) / n;
    if (context->check_errors("bench_shadows") > 0) state.SkipWithError("GL errors");
}

BENCHMARK(BM_ShadowCost)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MotionWalk)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

SINEW_BENCHMARK_MAIN()
