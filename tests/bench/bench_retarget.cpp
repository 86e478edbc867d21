// Retargeting the CMU capture BVH/01_01.bvh (38 joints, 2752 frames at 120/s, 22.9 s) onto
// X/BCN_Epileptic.X (58 joints, 3 skinned meshes), beside the animation chain of that character:
//   Setup        Retargeter: names to joints, rest alignment, hip-height ratio     (once per pair)
//   Offline      retarget_clip: the whole capture as a clip on BCN                  (once per clip)
//   Job          RetargetJob alone: one source pose to BCN's local pose             (per frame)
//   Chain/own    BCN's own clip: sample + local-to-model + palettes                 (per frame)
//   Chain/offline  the retargeted clip, the same chain (it is a normal clip)        (per frame)
//   Chain/runtime  sample the capture + RetargetJob + local-to-model + palettes     (per frame)
// Time advances 1/60 s per frame. ns_per_joint counts BCN's 58 joints. Allocations in the timed
// loops are counted through the replaced operator new and reported as allocs_per_iter.
// Run: bench_retarget --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "bench_main.hpp"

#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/retarget.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/import/load.hpp>

#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "../alloc_counter.hpp"

using namespace sinew;
using namespace sinew::animation;

namespace {

constexpr float frame = 1.0f / 60.0f;

struct Setup {
    Model source = import::load(std::string(SINEW_ASSIMP_MODELS) + "/BVH/01_01.bvh");
    Model target = import::load(std::string(SINEW_ASSIMP_MODELS) + "/X/BCN_Epileptic.X");
    JointMap map = humanoid_map(source.skeleton, target.skeleton);
    Retargeter retargeter{source.skeleton, target.skeleton, map};
    Clip retargeted = retarget_clip(retargeter, source.clips[0]);
};

const Setup& setup() {
    static const Setup s;
    return s;
}

void per_joint(benchmark::State& state, std::size_t joints, std::size_t allocations_made) {
    state.counters["ns_per_joint"] =
        benchmark::Counter(double(joints), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["allocs_per_iter"] = double(allocations_made) / double(state.iterations());
}

void BM_Retarget_Setup(benchmark::State& state) {
    const Setup& s = setup();
    for (auto _ : state) {
        Retargeter r(s.source.skeleton, s.target.skeleton, s.map);
        benchmark::DoNotOptimize(&r);
    }
}

void BM_Retarget_Offline(benchmark::State& state) {
    const Setup& s = setup();
    const Clip& clip = s.source.clips[0];
    std::size_t keys = 0;
    for (auto _ : state) {
        Clip c = retarget_clip(s.retargeter, clip);
        keys = c.rotation(std::size_t(s.retargeter.target_root())).size();
        benchmark::DoNotOptimize(c.rotations().data());
    }
    state.counters["keys"] = double(keys);
    // What a stored clip costs per character, against the capture it came from.
    state.counters["clip_KiB"] = double(s.retargeted.key_bytes()) / 1024.0;
    state.counters["source_KiB"] = double(clip.key_bytes()) / 1024.0;
    // Per key frame and target joint: the offline cost on the runtime's scale.
    state.counters["ns_per_joint_per_key"] =
        benchmark::Counter(double(keys * s.target.skeleton.size()),
                           benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Retarget_Job(benchmark::State& state) {
    const Setup& s = setup();
    const Clip& clip = s.source.clips[0];
    // Source poses sampled beforehand, a second of them, so only the job is timed.
    std::vector<Pose> poses(60, Pose(s.source.skeleton));
    SamplingContext sampling(clip);
    for (std::size_t i = 0; i < poses.size(); ++i)
        SamplingJob{&clip, 3.0f + float(i) * frame, Wrap::loop, &sampling, s.source.skeleton.rest(), poses[i]}.run();
    RetargetContext context(s.retargeter);
    Pose out(s.target.skeleton);
    std::size_t i = 0;
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        RetargetJob{&s.retargeter, &context, poses[i], out}.run();
        i = (i + 1) % poses.size();
        benchmark::DoNotOptimize(out.joints.data());
        benchmark::ClobberMemory();
    }
    per_joint(state, s.target.skeleton.size(), allocations.load() - before);
}

// One character's chain: sample (or sample the capture and retarget), local-to-model, palettes.
struct Chain {
    const Setup& s;
    const Clip& clip;
    SamplingContext context{clip};
    Pose source_locals;
    Pose locals;
    RetargetContext retarget_context;
    std::vector<glm::mat4> models;
    std::vector<std::vector<glm::mat4>> palettes;
    float time = 0.0f;

    Chain(const Setup& setup, const Clip& c, bool retarget)
        : s(setup), clip(c), source_locals(setup.source.skeleton), locals(setup.target.skeleton),
          models(setup.target.skeleton.size()) {
        if (retarget) retarget_context.bind(setup.retargeter);
        for (const SkinnedMesh& m : setup.target.meshes) palettes.emplace_back(m.joints.size());
    }

    void step(bool retarget) {
        time += frame;
        if (time >= clip.duration()) time -= clip.duration();
        const Skeleton& target = s.target.skeleton;
        if (retarget) {
            SamplingJob{&clip, time, Wrap::loop, &context, s.source.skeleton.rest(), source_locals}.run();
            RetargetJob{&s.retargeter, &retarget_context, source_locals, locals}.run();
        } else {
            SamplingJob{&clip, time, Wrap::loop, &context, target.rest(), locals}.run();
        }
        LocalToModelJob{&target, locals, models}.run();
        for (std::size_t m = 0; m < palettes.size(); ++m)
            PaletteJob{models, s.target.meshes[m].joints, s.target.meshes[m].inverse_bind, palettes[m], {}, {}}.run();
    }
};

void run_chain(benchmark::State& state, const Clip& clip, bool retarget) {
    const Setup& s = setup();
    Chain chain(s, clip, retarget);
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        chain.step(retarget);
        benchmark::DoNotOptimize(chain.palettes.data());
        benchmark::ClobberMemory();
    }
    per_joint(state, s.target.skeleton.size(), allocations.load() - before);
}

void BM_Chain_Own(benchmark::State& state) { run_chain(state, setup().target.clips[0], false); }
void BM_Chain_Offline(benchmark::State& state) { run_chain(state, setup().retargeted, false); }
void BM_Chain_Runtime(benchmark::State& state) { run_chain(state, setup().source.clips[0], true); }

}  // namespace

BENCHMARK(BM_Retarget_Setup)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Retarget_Offline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Retarget_Job);
BENCHMARK(BM_Chain_Own);
BENCHMARK(BM_Chain_Offline);
BENCHMARK(BM_Chain_Runtime);

SINEW_BENCHMARK_MAIN()
