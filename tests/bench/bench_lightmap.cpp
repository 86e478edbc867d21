// The lightmap bake of the demo's static scene (lightmap::demo_scene at demo_bake_settings:
// 8 texels a unit, 64 AO rays a texel): rays per second on one thread (per core), and the bake
// time with every hardware thread. Shadow and AO rays both count; the atlas and BVH build are
// in the bake time but not in the ray rate (BakeStats::seconds is the texel loop alone).
#include <sinew/lightmap/bake.hpp>

#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

namespace {

using namespace sinew;

void bake_demo(benchmark::State& state, int threads) {
    const lightmap::Scene scene = lightmap::demo_scene();
    lightmap::BakeSettings settings = lightmap::demo_bake_settings();
    settings.threads = threads;
    double rays = 0, loop_seconds = 0, texels = 0;
    for (auto _ : state) {
        const lightmap::Lightmap map = lightmap::bake(scene, settings);
        benchmark::DoNotOptimize(map.light.data());
        rays += double(map.stats.shadow_rays + map.stats.ao_rays);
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
}

void BM_BakeDemoOneThread(benchmark::State& state) { bake_demo(state, 1); }
void BM_BakeDemoAllThreads(benchmark::State& state) {
    bake_demo(state, int(std::max(1u, std::thread::hardware_concurrency())));
}

}  // namespace

BENCHMARK(BM_BakeDemoOneThread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BakeDemoAllThreads)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
