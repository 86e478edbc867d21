// Frame time of the demo scene (the walking character and its six box casters on the long
// ground) at 1280x720 on llvmpipe: without shadows, with one 2048 map, and with 4 cascades of
// 2048, each frame closed by glFinish. One iteration renders one frame of each, interleaved, so
// the ratios compare like with like on a noisy machine. Also the draws and triangles each
// cascade took: culling keeps a caster out of the cascades it does not touch.
#include "bench_main.hpp"
#include "scene.hpp"

#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/platform/context.hpp>

#include <epoxy/gl.h>
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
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

void BM_ShadowCost(benchmark::State& state) {
    auto context = platform::create_headless_context({});
    const engine::ShaderLibrary shaders;
    // The argument is the PCF radius of the lit pass: 0 is one hardware 2x2 tap a pixel.
    const int pcf = int(state.range(0));
    viewer::Scene none(*context, shaders, demo_scene(0, pcf));
    viewer::Scene single(*context, shaders, demo_scene(1, pcf));
    viewer::Scene cascades(*context, shaders, demo_scene(4, pcf));
    engine::RenderTarget target(1280, 720);
    double seconds[3] = {0, 0, 0};
    float time = 0.0f;
    for (auto _ : state) {
        time += 1.0f / 60.0f;
        viewer::Scene* scenes[3] = {&none, &single, &cascades};
        for (int i = 0; i < 3; ++i) {
            const auto start = Clock::now();
            target.bind();
            scenes[i]->draw(time, 1280, 720);
            glFinish();
            seconds[i] += std::chrono::duration<double>(Clock::now() - start).count();
        }
    }
    const double n = double(state.iterations());
    state.counters["none_ms"] = seconds[0] / n * 1e3;
    state.counters["one_map_ms"] = seconds[1] / n * 1e3;
    state.counters["cascades4_ms"] = seconds[2] / n * 1e3;
    state.counters["one_map_x"] = seconds[1] / seconds[0];
    state.counters["cascades4_x"] = seconds[2] / seconds[0];
    const auto stats = cascades.renderer().cascade_stats();
    for (std::size_t i = 0; i < stats.size(); ++i) {
        state.counters["c" + std::to_string(i) + "_draws"] = stats[i].draws;
        state.counters["c" + std::to_string(i) + "_tris"] = double(stats[i].triangles);
    }
    if (context->check_errors("bench_shadows") > 0) state.SkipWithError("GL errors");
}

BENCHMARK(BM_ShadowCost)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

SINEW_BENCHMARK_MAIN()
