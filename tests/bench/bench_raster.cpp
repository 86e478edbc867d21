// The software rasterizer on a 100k-triangle torus at 1280x720, one thread.
//   bench_raster --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// "triangles" is triangles submitted per second (a whole frame: clear, vertex stage, culling
// of the hidden half, fill with depth test); the target is 10 M/s for flat + edge function.
#include "bench_main.hpp"

#include <sinew/raster/raster.hpp>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using namespace sinew::raster;

struct Mesh {
    std::vector<glm::vec3> positions, normals;
    std::vector<std::uint32_t> indices;
};

Mesh torus(float major, float minor, int nu, int nv) {
    Mesh m;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const float t = 2 * std::numbers::pi_v<float> * float(i) / float(nu);
            const float p = 2 * std::numbers::pi_v<float> * float(j) / float(nv);
            const glm::vec3 n(std::cos(p) * std::cos(t), std::cos(p) * std::sin(t), std::sin(p));
            m.positions.push_back((major + minor * std::cos(p)) * glm::vec3(std::cos(t), std::sin(t), 0) +
                                  minor * glm::vec3(0, 0, std::sin(p)));
            m.normals.push_back(n);
        }
    auto at = [&](int i, int j) { return std::uint32_t((j % nv) * nu + (i % nu)); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

void render(benchmark::State& state, ShadeMode mode, FillMethod fill) {
    static const Mesh mesh = torus(1.0f, 0.45f, 250, 200);  // 100 000 triangles
    const glm::mat4 view_projection = glm::perspective(glm::radians(40.0f), 1280.0f / 720.0f, 0.1f, 20.0f) *
                                      glm::lookAt(glm::vec3(0, -3.0f, 2.2f), glm::vec3(0), glm::vec3(0, 0, 1));
    RasterTarget target(1280, 720);
    RasterOptions options;
    options.mode = mode;
    options.fill = fill;
    options.light_direction = {-0.5f, -1.0f, 1.2f};
    const RasterMesh view{mesh.positions, mesh.normals, mesh.indices};
    RasterStats stats;
    for (auto _ : state) {
        target.clear();
        stats = render_mesh(target, view, view_projection, glm::mat4(1), options);
        benchmark::DoNotOptimize(target.color.rgba.data());
        benchmark::ClobberMemory();
    }
    const double triangles = double(mesh.indices.size() / 3);
    state.counters["triangles"] = benchmark::Counter(triangles * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["pixels/frame"] = double(stats.pixels);
    state.counters["drawn"] = double(stats.triangles_in - stats.culled);
}

void BM_FlatEdgeFunction(benchmark::State& state) { render(state, ShadeMode::flat, FillMethod::edge_function); }
void BM_FlatLineSweep(benchmark::State& state) { render(state, ShadeMode::flat, FillMethod::line_sweep); }
void BM_Gouraud(benchmark::State& state) { render(state, ShadeMode::gouraud, FillMethod::edge_function); }
void BM_Mask(benchmark::State& state) { render(state, ShadeMode::mask, FillMethod::edge_function); }
void BM_Wireframe(benchmark::State& state) { render(state, ShadeMode::wireframe, FillMethod::edge_function); }

BENCHMARK(BM_FlatEdgeFunction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlatLineSweep)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Gouraud)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mask)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Wireframe)->Unit(benchmark::kMillisecond);

}  // namespace

SINEW_BENCHMARK_MAIN()
