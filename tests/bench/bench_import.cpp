// What import::load_isolated costs over import::load: a fork, the child's exit, and the Model
// sent through a pipe as animation::to_bytes and checked on arrival. Three skinned files of
// assimp-testmodels: small (simple_skin.gltf, 4 KB), medium (huesitos.fbx, 109 KB) and the
// largest skinned one (Testwuson.X, 819 KB). The ratio isolated / in-process is printed at the
// end, measured in the same run. The fork's cost is mostly scheduling: on a machine whose
// cores are busy the child waits for one, so run it on a quiet machine for the figures.
#include "bench_main.hpp"

#include <sinew/animation/model_binary.hpp>
#include <sinew/import/load.hpp>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

namespace {

const std::string models = SINEW_ASSIMP_MODELS;
const char* const files[] = {"glTF2/simple_skin/simple_skin.gltf", "FBX/huesitos.fbx", "X/Testwuson.X"};

template <bool isolated>
void BM_Load(benchmark::State& state) {
    const std::string path = models + "/" + files[state.range(0)];
    std::size_t bytes = 0;
    try {
        bytes = sinew::animation::to_bytes(sinew::import::load(path)).size();
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    for (auto _ : state) {
        try {
            auto model = isolated ? sinew::import::load_isolated(path) : sinew::import::load(path);
            benchmark::DoNotOptimize(model.meshes.data());
        } catch (const std::exception& e) {
            state.SkipWithError(e.what());
            break;
        }
    }
    state.SetLabel(std::string(files[state.range(0)]) + ", model " + std::to_string(bytes / 1024) + " KiB");
}
BENCHMARK(BM_Load<false>)->Name("BM_Load_InProcess")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Load<true>)->Name("BM_Load_Isolated")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

class OverheadReporter : public sinew::bench::ErrorCountingReporter {
public:
    std::map<std::string, double> real;  // benchmark name -> ms per load

    void ReportRuns(const std::vector<Run>& runs) override {
        ErrorCountingReporter::ReportRuns(runs);
        for (const Run& r : runs)
            if (!r.error_occurred && r.run_type == Run::RT_Iteration)
                real[r.run_name.function_name + "/" + r.run_name.args] = r.GetAdjustedRealTime();
    }
};

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    OverheadReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    std::printf("\nisolated load / in-process load (wall clock):\n");
    for (int i = 0; i < 3; ++i) {
        const auto a = reporter.real.find("BM_Load_InProcess/" + std::to_string(i)),
                   b = reporter.real.find("BM_Load_Isolated/" + std::to_string(i));
        if (a == reporter.real.end() || b == reporter.real.end() || a->second <= 0) continue;
        std::printf("  %-40s %5.2fx  (%.2f ms in-process, %.2f ms isolated, +%.2f ms)\n", files[i], b->second / a->second,
                    a->second, b->second, b->second - a->second);
    }
    benchmark::Shutdown();
    return reporter.exit_code();
}
