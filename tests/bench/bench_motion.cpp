// Issue 14's jobs against the yardstick of one character's whole animation chain, in the same
// run: the demo character (22 joints, one mesh) sampling "walk" and "idle", blending them,
// local-to-model and its palette. Then, per call: two-bone IK on a leg (the job alone, and with
// applying the corrections and re-running local-to-model below the hip), aim IK on the head,
// an aim down spine, chest, neck and head, foot placement (pelvis and both legs), the triggering job over one frame of the walk's
// contact track, and the root-motion delta over one frame. Time advances 1/60 s per call.
// Run: bench_motion --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Each job's median is printed as a fraction of the chain's at the end; allocations in the
// timed loops are counted through the replaced operator new and reported as allocs_per_iter.
#include <sinew/animation/aim_ik.hpp>
#include <sinew/animation/blending.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/animation/foot_placement.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/root_motion.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/track_triggering.hpp>
#include <sinew/animation/two_bone_ik.hpp>

#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "../alloc_counter.hpp"

using namespace sinew::animation;

namespace {

constexpr float frame = 1.0f / 60.0f;

struct Character {
    Model model = sinew::demo::make_character();
    MotionTrack motion = sinew::demo::make_walk_motion();
    SamplingContext walk_context{model.clips[0]}, idle_context{model.clips[1]};
    Pose walk{model.skeleton}, idle{model.skeleton}, blended{model.skeleton};
    std::vector<glm::mat4> models = std::vector<glm::mat4>(model.skeleton.size());
    std::vector<AffineRows> rows = std::vector<AffineRows>(model.meshes[0].joints.size());
    std::int32_t thigh = model.skeleton.find("l_thigh"), shin = model.skeleton.find("l_shin"),
                 foot = model.skeleton.find("l_foot"), head = model.skeleton.find("head");
    std::vector<std::int32_t> spine{model.skeleton.find("spine"), model.skeleton.find("chest"),
                                    model.skeleton.find("neck"), head};
    std::vector<float> spine_weights{0.2f, 0.3f, 0.5f, 1.0f};
    float time = 0.0f;

    // The yardstick: everything a character's animation costs per frame before any IK.
    void chain() {
        SamplingJob{&model.clips[0], time, Wrap::loop, &walk_context, model.skeleton.rest(), walk}.run();
        SamplingJob{&model.clips[1], time, Wrap::loop, &idle_context, model.skeleton.rest(), idle}.run();
        const BlendLayer layers[] = {{walk, 0.7f, {}}, {idle, 0.3f, {}}};
        BlendingJob{layers, {}, model.skeleton.rest(), blended}.run();
        LocalToModelJob{&model.skeleton, blended, models}.run();
        const SkinnedMesh& mesh = model.meshes[0];
        PaletteJob{models, mesh.joints, mesh.inverse_bind, {}, rows, {}}.run();
    }
    glm::vec3 foot_target() const {
        // Somewhere a step could put the foot: below the hip, moving with time.
        return glm::vec3(models[std::size_t(thigh)][3]) + glm::vec3(0.05f * std::sin(time), -0.7f, 0.1f * std::cos(time));
    }
    glm::vec3 look_target() const { return {2.0f * std::sin(time), 1.6f, 2.0f + std::cos(time)}; }
};

Character& character() {
    static Character c;
    return c;
}

void finish(benchmark::State& state, std::size_t before) {
    state.counters["allocs_per_iter"] = double(allocations.load() - before) / double(state.iterations());
}

void BM_Chain_OneCharacter(benchmark::State& state) {
    Character& c = character();
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        c.time += frame;
        c.chain();
        benchmark::DoNotOptimize(c.rows.data());
        benchmark::ClobberMemory();
    }
    finish(state, before);
}

void BM_TwoBoneIK_Job(benchmark::State& state) {
    Character& c = character();
    c.chain();
    glm::quat start, middle;
    bool reached;
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        c.time += frame;
        TwoBoneIKJob job{&c.model.skeleton, c.models, c.thigh, c.shin, c.foot, c.foot_target(), {0, 0, 1}, {1, 0, 0}};
        job.start_correction = &start;
        job.middle_correction = &middle;
        job.reached = &reached;
        job.run();
        benchmark::DoNotOptimize(start);
        benchmark::DoNotOptimize(middle);
    }
    finish(state, before);
}

// What a game pays per leg: the job, the two corrections, local-to-model below the hip.
void BM_TwoBoneIK_ApplyAndUpdate(benchmark::State& state) {
    Character& c = character();
    c.chain();
    const Pose sampled = c.blended;
    glm::quat start, middle;
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        c.time += frame;
        c.blended.joints[std::size_t(c.thigh)] = sampled.joints[std::size_t(c.thigh)];
        c.blended.joints[std::size_t(c.shin)] = sampled.joints[std::size_t(c.shin)];
        TwoBoneIKJob job{&c.model.skeleton, c.models, c.thigh, c.shin, c.foot, c.foot_target(), {0, 0, 1}, {1, 0, 0}};
        job.start_correction = &start;
        job.middle_correction = &middle;
        job.run();
        apply_correction(c.blended.joints[std::size_t(c.thigh)], start);
        apply_correction(c.blended.joints[std::size_t(c.shin)], middle);
        LocalToModelJob{&c.model.skeleton, c.blended, c.models, glm::mat4(1.0f), c.thigh}.run();
        benchmark::DoNotOptimize(c.models.data());
        benchmark::ClobberMemory();
    }
    finish(state, before);
}

void BM_AimIK_Job(benchmark::State& state) {
    Character& c = character();
    c.chain();
    glm::quat correction;
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        c.time += frame;
        AimIKJob{c.models[std::size_t(c.head)], c.look_target(), {0, 0, 1}, {0, 0.08f, 0.1f}, {0, 1, 0}, {0, 1, 0}, 0.0f,
                 1.0f, &correction}
            .run();
        benchmark::DoNotOptimize(correction);
    }
    finish(state, before);
}

// Four joints, each aimed, corrected and its part of the chain recomputed, then the spine's
// subtree (arms included) recomputed once.
void BM_AimChain_SpineToHead(benchmark::State& state) {
    Character& c = character();
    c.chain();
    const Pose sampled = c.blended;
    const std::vector<glm::mat4> sampled_models = c.models;
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        c.time += frame;
        for (std::int32_t j : c.spine) c.blended.joints[std::size_t(j)] = sampled.joints[std::size_t(j)];
        AimChainJob{&c.model.skeleton, c.spine, c.spine_weights, c.look_target(), {0, 0, 1}, {0, 0.08f, 0.1f},
                    {0, 1, 0}, {0, 1, 0}, 0.0f, c.blended, c.models}
            .run();
        benchmark::DoNotOptimize(c.models.data());
        benchmark::ClobberMemory();
    }
    finish(state, before);
}

// Both feet over different ground (a step under one), the pelvis moved, both legs solved. Each
// call also copies the sampled pose back and re-runs the full local-to-model (22 joints), to
// start from the same pose: subtract BM_Chain's local-to-model share to compare.
void BM_FootPlacement_TwoLegs(benchmark::State& state) {
    Character& c = character();
    c.chain();
    const Pose sampled = c.blended;
    const Skeleton& sk = c.model.skeleton;
    const LegChain legs[] = {{c.thigh, c.shin, c.foot, {1, 0, 0}, 0.15f},
                             {sk.find("r_thigh"), sk.find("r_shin"), sk.find("r_foot"), {1, 0, 0}, 0.0f}};
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        c.blended = sampled;  // a copy of 22 transforms, no allocation: the sizes match
        LocalToModelJob{&sk, c.blended, c.models}.run();
        FootPlacementJob{&sk, sk.find("hips"), legs, 0.0f, {0, 0, 1}, 1.0f, c.blended, c.models}.run();
        benchmark::DoNotOptimize(c.models.data());
        benchmark::ClobberMemory();
    }
    finish(state, before);
}

void BM_TrackTriggering_OneFrame(benchmark::State& state) {
    Character& c = character();
    const Clip& walk = c.model.clips[0];
    const FloatTrack& contact = walk.float_tracks()[0];
    TrackEdge edges[8];
    std::size_t count = 0, total = 0;
    float t = 0.0f;
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        // A game keeps its playback time in the loop; the window still crosses the wrap.
        const float next = t + frame;
        TrackTriggeringJob{&contact, walk.duration(), Wrap::loop, t, next, 0.5f, edges, &count}.run();
        t = next >= walk.duration() ? next - walk.duration() : next;
        total += count;
        benchmark::DoNotOptimize(edges);
    }
    finish(state, before);  // before adding a counter: the map's node is an allocation
    state.counters["edges_per_second_of_play"] = double(total) / (double(state.iterations()) * double(frame));
}

void BM_RootMotion_OneFrame(benchmark::State& state) {
    Character& c = character();
    Motion delta;
    double t = 0.0;
    const std::size_t before = allocations.load();
    for (auto _ : state) {
        RootMotionJob{&c.motion, t, t + frame, Wrap::loop, &delta}.run();
        t += frame;  // unwrapped: the job only counts the loops between the two times
        benchmark::DoNotOptimize(delta);
    }
    finish(state, before);
}

BENCHMARK(BM_Chain_OneCharacter);
BENCHMARK(BM_TwoBoneIK_Job);
BENCHMARK(BM_TwoBoneIK_ApplyAndUpdate);
BENCHMARK(BM_AimIK_Job);
BENCHMARK(BM_AimChain_SpineToHead);
BENCHMARK(BM_FootPlacement_TwoLegs);
BENCHMARK(BM_TrackTriggering_OneFrame);
BENCHMARK(BM_RootMotion_OneFrame);

// Remembers each run's CPU time (the median when aggregates are reported), so the fractions
// come from the same run. CPU time, so other processes preempting the run do not skew them.
class FractionReporter : public benchmark::ConsoleReporter {
public:
    std::map<std::string, double> time;
    std::map<std::string, std::string> kind;

    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs) {
            if (r.error_occurred) continue;
            const std::string name = r.run_name.str();
            const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
            const bool single = r.run_type == Run::RT_Iteration;
            if (median || (single && !kind.count(name))) {
                time[name] = r.GetAdjustedCPUTime();
                kind[name] = median ? "median" : "single run";
            }
        }
    }
};

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    character();
    FractionReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    const auto chain = reporter.time.find("BM_Chain_OneCharacter");
    if (chain != reporter.time.end() && chain->second > 0) {
        std::printf("\nns per call, and as a fraction of one character's chain (%.0f ns, %s):\n", chain->second,
                    reporter.kind.at(chain->first).c_str());
        for (const auto& [name, ns] : reporter.time)
            if (name != chain->first) std::printf("  %-32s %8.1f ns  %6.3f of the chain\n", name.c_str(), ns, ns / chain->second);
    }
    benchmark::Shutdown();
    return 0;
}
