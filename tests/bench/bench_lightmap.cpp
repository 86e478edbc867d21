// The lightmap bake of the demo's static scene (lightmap::demo_scene at demo_bake_settings:
// 8 texels a unit, 64 AO rays and 64 bounce rays a texel): rays per second on one thread (per
// core), and the bake time with every hardware thread. Shadow, AO and bounce rays all count;
// the atlas and BVH build are in the bake time but not in the ray rate (BakeStats::seconds is
// the texel passes alone).
// And the frame of 09_lightmaps' static scene at 1280x720 on llvmpipe, lit by its map in one
// pass and in the handbook's two, against the unlit frame (base colours alone), interleaved
// in one loop so the ratios compare like with like; no character, no cascades.
#include "lightmapped_scene.hpp"

#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/lightmap/bake.hpp>
#include <sinew/platform/context.hpp>

#include <epoxy/gl.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <thread>

namespace {

using namespace sinew;

void bake_demo(benchmark::State& state, int threads) {
    const lightmap::Scene scene = lightmap::demo_scene();
    lightmap::BakeSettings settings = lightmap::demo_bake_settings();
    settings.threads = threads;
    double rays = 0, loop_seconds = 0, texels = 0, cpu_seconds = 0;
    for (auto _ : state) {
        const std::clock_t cpu = std::clock();
        const lightmap::Lightmap map = lightmap::bake(scene, settings);
        cpu_seconds += double(std::clock() - cpu) / CLOCKS_PER_SEC;
        benchmark::DoNotOptimize(map.light.data());
        rays += double(map.stats.shadow_rays + map.stats.ao_rays + map.stats.bounce_rays);
        loop_seconds += map.stats.seconds;
        texels = double(map.stats.texels);
        state.counters["atlas_texels"] = double(map.width()) * map.height();
    }
    const double n = double(state.iterations());
    state.counters["texels"] = texels;
    state.counters["rays_per_bake"] = rays / n;
    state.counters["threads"] = threads;
    // Rays over the texel loop's own time, divided by the threads: per core.
    state.counters["rays_per_s_per_core"] = rays / loop_seconds / threads;
    // The same over the CPU time every thread spent (the whole bake): what a core does when the
    // machine is shared and wall time is not the bake's own.
    state.counters["rays_per_cpu_s"] = rays / cpu_seconds;
}

void BM_BakeDemoOneThread(benchmark::State& state) { bake_demo(state, 1); }
void BM_BakeDemoAllThreads(benchmark::State& state) {
    bake_demo(state, int(std::max(1u, std::thread::hardware_concurrency())));
}

void BM_LightmapFrame(benchmark::State& state) {
    using Options = samples::LightmapSceneOptions;
    auto context = platform::create_headless_context({});
    const engine::ShaderLibrary shaders;
    Options o;
    o.character = false;
    o.cascades = 0;
    o.cache = std::filesystem::temp_directory_path() / "sinew_bench_lightmap";
    samples::LightmappedScene scene(*context, shaders, o);
    engine::RenderTarget target(1280, 720);
    const Options::Method methods[3] = {Options::Method::one_pass, Options::Method::one_pass, Options::Method::two_pass};
    const Options::Show shows[3] = {Options::Show::unlit, Options::Show::lit, Options::Show::lit};
    double seconds[3] = {0, 0, 0};
    for (auto _ : state) {
        for (int i = 0; i < 3; ++i) {
            scene.set_method(methods[i]);
            scene.set_show(shows[i]);
            const auto start = std::chrono::steady_clock::now();
            target.bind();
            scene.draw(0.0f, 1280, 720);
            glFinish();
            seconds[i] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
    }
    const double n = double(state.iterations());
    state.counters["unlit_ms"] = seconds[0] / n * 1e3;
    state.counters["one_pass_ms"] = seconds[1] / n * 1e3;
    state.counters["two_pass_ms"] = seconds[2] / n * 1e3;
    state.counters["one_pass_x"] = seconds[1] / seconds[0];
    state.counters["two_pass_x"] = seconds[2] / seconds[0];
}

}  // namespace

BENCHMARK(BM_LightmapFrame)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BakeDemoOneThread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BakeDemoAllThreads)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
