// sample + local-to-model + palette, and CPU skinning: sinew's jobs against the way most
// tutorials do it, in the same binary. Setup fixed by issue 3 so figures compare with other
// runtimes: 64 joints (a root and 3 chains of 21), one 2 s clip with 61 keys (30/s) on every
// T, R and S track, time advancing 1/60 s per call, 1 and 1000 characters each with its own
// playback state and time phase; skinning 10,000 vertices with 4 influences, positions and
// normals. Before timing, the palettes and skinned vertices of both ways are compared (and
// every job validated); any difference over 1e-5 exits 1.
// Run: bench_animation --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The ratios of the medians are printed at the end. Allocations in the timed loops are counted
// through the replaced operator new below and reported as allocs_per_iter.
#include "bench_main.hpp"

#include <sinew/animation/clip.hpp>
#include <sinew/animation/compressed_clip.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/isa.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/skinning.hpp>
#include <sinew/import/load.hpp>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <new>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "../alloc_counter.hpp"
#include "../worst.hpp"

using namespace sinew::animation;

namespace {

constexpr int joint_count = 64;
constexpr int key_count = 61;
constexpr float duration = 2.0f;
constexpr float frame = 1.0f / 60.0f;
constexpr int vertex_count = 10000;

struct Setup {
    Skeleton skeleton;
    Clip clip;
    std::vector<std::uint16_t> palette_joints;
    std::vector<glm::mat4> inverse_bind;
    // The tutorial's data: a vector of keys per track.
    struct VectorKey {
        float time;
        glm::vec3 value;
    };
    struct RotationKey {
        float time;
        glm::quat value;
    };
    struct Track {
        std::vector<VectorKey> translation, scale;
        std::vector<RotationKey> rotation;
    };
    std::vector<Track> tracks;
    // Skinning input.
    std::vector<glm::u16vec4> slots;
    std::vector<glm::vec4> weights;
    std::vector<glm::vec3> positions, normals;
};

const Setup& setup() {
    static const Setup s = [] {
        Setup s;
        std::vector<std::string> names;
        std::vector<std::int32_t> parents;
        std::vector<Transform> rest;
        names.push_back("root");
        parents.push_back(-1);
        rest.push_back({});
        for (int chain = 0; chain < 3; ++chain)
            for (int i = 0; i < 21; ++i) {
                char name[16];
                std::snprintf(name, sizeof name, "c%d_%d", chain, i);  // GCC 12 warns (-Wrestrict) on the string sum
                names.push_back(name);
                parents.push_back(i == 0 ? 0 : std::int32_t(names.size() - 2));
                rest.push_back({{0.0f, 0.1f, 0.0f}, glm::angleAxis(0.3f * float(chain), glm::vec3(0, 1, 0)), glm::vec3(1.0f)});
            }
        std::vector<glm::mat4> models(joint_count);
        Skeleton bind(names, parents, rest);
        LocalToModelJob{&bind, bind.rest(), models}.run();
        for (auto& m : models) s.inverse_bind.push_back(glm::inverse(m));
        s.skeleton = Skeleton(names, parents, rest, s.inverse_bind);
        for (int j = 0; j < joint_count; ++j) s.palette_joints.push_back(std::uint16_t(j));

        s.clip = Clip("bench", duration, joint_count);
        s.tracks.resize(joint_count);
        std::vector<float> times(key_count);
        for (int k = 0; k < key_count; ++k) times[k] = float(k) / 30.0f;
        for (int j = 0; j < joint_count; ++j) {
            std::vector<glm::vec3> t(key_count), sc(key_count);
            std::vector<glm::quat> r(key_count);
            for (int k = 0; k < key_count; ++k) {
                float a = times[k] * 3.14159f + 0.1f * float(j);
                t[k] = glm::vec3(0.01f * std::sin(a), 0.1f + 0.01f * std::cos(a), 0.005f * std::sin(2 * a));
                r[k] = glm::angleAxis(0.6f * std::sin(a), glm::normalize(glm::vec3(std::cos(a), 1.0f, std::sin(0.5f * a))));
                sc[k] = glm::vec3(1.0f + 0.05f * std::sin(a));
                s.tracks[j].translation.push_back({times[k], t[k]});
                s.tracks[j].rotation.push_back({times[k], r[k]});
                s.tracks[j].scale.push_back({times[k], sc[k]});
            }
            s.clip.set_translation(j, times, t);
            s.clip.set_rotation(j, times, r);
            s.clip.set_scale(j, times, sc);
        }

        std::mt19937 rng(42);
        std::uniform_int_distribution<int> joint(0, joint_count - 1);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f), w01(0.05f, 1.0f);
        for (int v = 0; v < vertex_count; ++v) {
            glm::u16vec4 slot;
            for (int i = 0; i < 4; ++i) slot[i] = std::uint16_t(joint(rng));
            glm::vec4 w(w01(rng), w01(rng), w01(rng), w01(rng));
            w /= w.x + w.y + w.z + w.w;
            s.slots.push_back(slot);
            s.weights.push_back(w);
            s.positions.push_back({u(rng), 2.0f * u(rng), u(rng)});
            s.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.001f)));
        }
        return s;
    }();
    return s;
}

// ---- sinew ----

struct Character {
    SamplingContext context;
    Pose locals;
    std::vector<glm::mat4> models, palette;
    float time;
};

// ns per joint over all characters, and the allocations the timed loop made per iteration.
void report_per_joint(benchmark::State& state, int characters, std::size_t allocations_made) {
    state.counters["ns_per_joint"] = benchmark::Counter(double(characters * joint_count),
                                                         benchmark::Counter::kIsIterationInvariantRate |
                                                             benchmark::Counter::kInvert);
    state.counters["allocs_per_iter"] = double(allocations_made) / double(state.iterations());
}

// The palette both skinning benchmarks skin with: the clip at 0.5 s, through sinew's jobs.
std::vector<glm::mat4> palette_at_half_second(const Setup& s) {
    std::vector<glm::mat4> models(joint_count), palette(joint_count);
    Pose locals(s.skeleton);
    SamplingContext context(s.clip);
    SamplingJob{&s.clip, 0.5f, Wrap::loop, &context, s.skeleton.rest(), locals}.run();
    LocalToModelJob{&s.skeleton, locals, models}.run();
    PaletteJob{models, s.palette_joints, s.inverse_bind, palette, {}, {}}.run();
    return palette;
}

// One character's frame through sinew's jobs, the palette fused into local-to-model (the
// bench mesh's slots are the skeleton's joints); false when a job refused its input.
LocalToModelJob fused_job(const Setup& s, Character& c) {
    LocalToModelJob job{&s.skeleton, c.locals, c.models};
    job.inverse_bind = s.inverse_bind;
    job.palette = c.palette;
    return job;
}
bool sinew_step(const Setup& s, Character& c) {
    bool ok = SamplingJob{&s.clip, c.time, Wrap::loop, &c.context, s.skeleton.rest(), c.locals}.run();
    ok &= fused_job(s, c).run();
    return ok;
}

// The bench clip as a runtime clip at the default tolerance, keys not reduced.
const CompressedClip& runtime_clip() {
    static const CompressedClip clip = compress_clip(setup().clip, setup().skeleton);
    return clip;
}
bool runtime_step(const Setup& s, Character& c) {
    bool ok = SamplingJob{nullptr, c.time, Wrap::loop, &c.context, s.skeleton.rest(), c.locals, &runtime_clip()}.run();
    ok &= fused_job(s, c).run();
    return ok;
}

// The chain on the runtime clip: what a game shipping compressed clips pays.
void BM_Sinew_SampleHierarchyPalette_Runtime(benchmark::State& state) {
    const Setup& s = setup();
    const int characters = int(state.range(0));
    std::vector<Character> crowd(characters);
    for (int i = 0; i < characters; ++i) {
        crowd[i].context.bind(runtime_clip());
        crowd[i].locals = Pose(s.skeleton);
        crowd[i].models.resize(joint_count);
        crowd[i].palette.resize(joint_count);
        crowd[i].time = std::fmod(0.37f * float(i), duration);
    }
    bool ok = true;
    std::size_t before = allocations.load();
    for (auto _ : state) {
        for (Character& c : crowd) {
            c.time += frame;
            if (c.time >= duration) c.time -= duration;
            ok &= runtime_step(s, c);
            benchmark::DoNotOptimize(c.palette.data());
        }
        benchmark::ClobberMemory();
    }
    report_per_joint(state, characters, allocations.load() - before);
    if (!ok) state.SkipWithError("a job's run() returned false");
}

void BM_Sinew_Stage_Sample_Runtime(benchmark::State& state) {
    const Setup& s = setup();
    const int characters = int(state.range(0));
    std::vector<Character> crowd(characters);
    for (int i = 0; i < characters; ++i) {
        crowd[i].context.bind(runtime_clip());
        crowd[i].locals = Pose(s.skeleton);
        crowd[i].time = std::fmod(0.37f * float(i), duration);
    }
    bool ok = true;
    std::size_t before = allocations.load();
    for (auto _ : state) {
        for (Character& c : crowd) {
            c.time += frame;
            if (c.time >= duration) c.time -= duration;
            ok &= SamplingJob{nullptr, c.time, Wrap::loop, &c.context, s.skeleton.rest(), c.locals, &runtime_clip()}.run();
            benchmark::DoNotOptimize(c.locals.joints.data());
        }
        benchmark::ClobberMemory();
    }
    report_per_joint(state, characters, allocations.load() - before);
    if (!ok) state.SkipWithError("SamplingJob::run() returned false");
}

void BM_Sinew_SampleHierarchyPalette(benchmark::State& state) {
    const Setup& s = setup();
    const int characters = int(state.range(0));
    std::vector<Character> crowd(characters);
    for (int i = 0; i < characters; ++i) {
        crowd[i].context.bind(s.clip);
        crowd[i].locals = Pose(s.skeleton);
        crowd[i].models.resize(joint_count);
        crowd[i].palette.resize(joint_count);
        crowd[i].time = std::fmod(0.37f * float(i), duration);
    }
    bool ok = true;
    std::size_t before = allocations.load();
    for (auto _ : state) {
        for (Character& c : crowd) {
            c.time += frame;
            if (c.time >= duration) c.time -= duration;
            ok &= sinew_step(s, c);
            benchmark::DoNotOptimize(c.palette.data());
        }
        benchmark::ClobberMemory();
    }
    report_per_joint(state, characters, allocations.load() - before);
    if (!ok) state.SkipWithError("a job's run() returned false");
}

// The chain's stages one at a time, each over the crowd (ns per joint): sampling alone, then
// local-to-model of the sampled pose, then the standalone palette job of the model matrices.
std::vector<Character> make_crowd(const Setup& s, int characters) {
    std::vector<Character> crowd(characters);
    for (int i = 0; i < characters; ++i) {
        crowd[i].context.bind(s.clip);
        crowd[i].locals = Pose(s.skeleton);
        crowd[i].models.resize(joint_count);
        crowd[i].palette.resize(joint_count);
        crowd[i].time = std::fmod(0.37f * float(i), duration);
        sinew_step(s, crowd[i]);
    }
    return crowd;
}

void BM_Sinew_Stage_Sample(benchmark::State& state) {
    const Setup& s = setup();
    std::vector<Character> crowd = make_crowd(s, int(state.range(0)));
    bool ok = true;
    std::size_t before = allocations.load();
    for (auto _ : state) {
        for (Character& c : crowd) {
            c.time += frame;
            if (c.time >= duration) c.time -= duration;
            ok &= SamplingJob{&s.clip, c.time, Wrap::loop, &c.context, s.skeleton.rest(), c.locals}.run();
            benchmark::DoNotOptimize(c.locals.joints.data());
        }
        benchmark::ClobberMemory();
    }
    report_per_joint(state, int(crowd.size()), allocations.load() - before);
    if (!ok) state.SkipWithError("SamplingJob::run() returned false");
}

void BM_Sinew_Stage_LocalToModel(benchmark::State& state) {
    const Setup& s = setup();
    std::vector<Character> crowd = make_crowd(s, int(state.range(0)));
    bool ok = true;
    std::size_t before = allocations.load();
    for (auto _ : state) {
        for (Character& c : crowd) {
            ok &= LocalToModelJob{&s.skeleton, c.locals, c.models}.run();
            benchmark::DoNotOptimize(c.models.data());
        }
        benchmark::ClobberMemory();
    }
    report_per_joint(state, int(crowd.size()), allocations.load() - before);
    if (!ok) state.SkipWithError("LocalToModelJob::run() returned false");
}

// Local-to-model with the palette fused into it: what the chain runs after sampling.
void BM_Sinew_Stage_FusedHierarchyPalette(benchmark::State& state) {
    const Setup& s = setup();
    std::vector<Character> crowd = make_crowd(s, int(state.range(0)));
    bool ok = true;
    std::size_t before = allocations.load();
    for (auto _ : state) {
        for (Character& c : crowd) {
            ok &= fused_job(s, c).run();
            benchmark::DoNotOptimize(c.palette.data());
        }
        benchmark::ClobberMemory();
    }
    report_per_joint(state, int(crowd.size()), allocations.load() - before);
    if (!ok) state.SkipWithError("LocalToModelJob::run() (fused palette) returned false");
}

void BM_Sinew_Stage_Palette(benchmark::State& state) {
    const Setup& s = setup();
    std::vector<Character> crowd = make_crowd(s, int(state.range(0)));
    bool ok = true;
    std::size_t before = allocations.load();
    for (auto _ : state) {
        for (Character& c : crowd) {
            ok &= PaletteJob{c.models, s.palette_joints, s.inverse_bind, c.palette, {}, {}}.run();
            benchmark::DoNotOptimize(c.palette.data());
        }
        benchmark::ClobberMemory();
    }
    report_per_joint(state, int(crowd.size()), allocations.load() - before);
    if (!ok) state.SkipWithError("PaletteJob::run() returned false");
}

void BM_Sinew_Skinning(benchmark::State& state) {
    const Setup& s = setup();
    const std::vector<glm::mat4> palette = palette_at_half_second(s);
    std::vector<glm::vec3> out_p(vertex_count), out_n(vertex_count);
    const SkinningJob job{SkinningMethod::linear, palette, {}, s.slots, s.weights, s.positions, s.normals, out_p, out_n};
    if (!job.validate()) return state.SkipWithError("SkinningJob::validate() failed");
    bool ok = true;
    std::size_t before = allocations.load();
    for (auto _ : state) {
        ok &= job.run();
        benchmark::DoNotOptimize(out_p.data());
        benchmark::DoNotOptimize(out_n.data());
        benchmark::ClobberMemory();
    }
    std::size_t after = allocations.load();
    state.counters["ns_per_vertex"] = benchmark::Counter(double(vertex_count), benchmark::Counter::kIsIterationInvariantRate |
                                                                                  benchmark::Counter::kInvert);
    state.counters["allocs_per_iter"] = double(after - before) / double(state.iterations());
    if (!ok) state.SkipWithError("SkinningJob::run() returned false");
}

// ---- the tutorial way ----

template <class Key>
std::size_t find_linear(const std::vector<Key>& keys, float t) {
    for (std::size_t i = 0; i + 1 < keys.size(); ++i)
        if (t < keys[i + 1].time) return i;
    return keys.size() - 2;
}

struct BaselineCharacter {
    std::vector<glm::mat4> globals, palette;
    float time;
};

// The tutorial code is flattened (every glm call inlined into it), so its speed does not hang
// on how GCC's inliner happens to weigh this file: at -O2 it left glm's mat4 product out of
// line in one build of this file and inlined it in another, a 4x difference in the baseline.
#define SINEW_BASELINE __attribute__((flatten, noinline))

SINEW_BASELINE void baseline_step(const Setup& s, std::span<const std::int32_t> parents, BaselineCharacter& c) {
    const float t = c.time;
    for (int j = 0; j < joint_count; ++j) {
        const Setup::Track& track = s.tracks[j];
        std::size_t k = find_linear(track.translation, t);
        float f = (t - track.translation[k].time) / (track.translation[k + 1].time - track.translation[k].time);
        glm::vec3 p = glm::mix(track.translation[k].value, track.translation[k + 1].value, f);
        k = find_linear(track.rotation, t);
        f = (t - track.rotation[k].time) / (track.rotation[k + 1].time - track.rotation[k].time);
        glm::quat r = glm::normalize(glm::slerp(track.rotation[k].value, track.rotation[k + 1].value, f));
        k = find_linear(track.scale, t);
        f = (t - track.scale[k].time) / (track.scale[k + 1].time - track.scale[k].time);
        glm::vec3 sc = glm::mix(track.scale[k].value, track.scale[k + 1].value, f);
        glm::mat4 local = glm::translate(glm::mat4(1.0f), p) * glm::mat4_cast(r) * glm::scale(glm::mat4(1.0f), sc);
        c.globals[j] = parents[j] < 0 ? local : c.globals[parents[j]] * local;
        c.palette[j] = c.globals[j] * s.inverse_bind[j];
    }
}

SINEW_BASELINE void baseline_skin(const Setup& s, std::span<const glm::mat4> palette, std::span<glm::vec3> out_p,
                   std::span<glm::vec3> out_n) {
    for (int v = 0; v < vertex_count; ++v) {
        const glm::u16vec4 j = s.slots[v];
        const glm::vec4 w = s.weights[v];
        glm::mat4 skin = palette[j.x] * w.x + palette[j.y] * w.y + palette[j.z] * w.z + palette[j.w] * w.w;
        out_p[v] = glm::vec3(skin * glm::vec4(s.positions[v], 1.0f));
        out_n[v] = glm::normalize(glm::mat3(skin) * s.normals[v]);
    }
}

void BM_Baseline_SampleHierarchyPalette(benchmark::State& state) {
    const Setup& s = setup();
    const int characters = int(state.range(0));
    std::vector<BaselineCharacter> crowd(characters);
    for (int i = 0; i < characters; ++i) {
        crowd[i].globals.resize(joint_count);
        crowd[i].palette.resize(joint_count);
        crowd[i].time = std::fmod(0.37f * float(i), duration);
    }
    const auto parents = s.skeleton.parents();
    std::size_t before = allocations.load();
    for (auto _ : state) {
        for (BaselineCharacter& c : crowd) {
            c.time += frame;
            if (c.time >= duration) c.time -= duration;
            baseline_step(s, parents, c);
            benchmark::DoNotOptimize(c.palette.data());
        }
        benchmark::ClobberMemory();
    }
    report_per_joint(state, characters, allocations.load() - before);
}

// The tutorial's stages one at a time: its sampling into a local matrix per joint, its
// hierarchy (parent * local), its palette (global * inverse bind).
struct BaselineStages {
    std::vector<glm::mat4> locals, globals, palette;
    float time;
};

SINEW_BASELINE void baseline_sample(const Setup& s, BaselineStages& c) {
    const float t = c.time;
    for (int j = 0; j < joint_count; ++j) {
        const Setup::Track& track = s.tracks[j];
        std::size_t k = find_linear(track.translation, t);
        float f = (t - track.translation[k].time) / (track.translation[k + 1].time - track.translation[k].time);
        glm::vec3 p = glm::mix(track.translation[k].value, track.translation[k + 1].value, f);
        k = find_linear(track.rotation, t);
        f = (t - track.rotation[k].time) / (track.rotation[k + 1].time - track.rotation[k].time);
        glm::quat r = glm::normalize(glm::slerp(track.rotation[k].value, track.rotation[k + 1].value, f));
        k = find_linear(track.scale, t);
        f = (t - track.scale[k].time) / (track.scale[k + 1].time - track.scale[k].time);
        glm::vec3 sc = glm::mix(track.scale[k].value, track.scale[k + 1].value, f);
        c.locals[j] = glm::translate(glm::mat4(1.0f), p) * glm::mat4_cast(r) * glm::scale(glm::mat4(1.0f), sc);
    }
}

SINEW_BASELINE void baseline_hierarchy(std::span<const std::int32_t> parents, BaselineStages& c) {
    for (int j = 0; j < joint_count; ++j) c.globals[j] = parents[j] < 0 ? c.locals[j] : c.globals[parents[j]] * c.locals[j];
}

SINEW_BASELINE void baseline_palette(const Setup& s, BaselineStages& c) {
    for (int j = 0; j < joint_count; ++j) c.palette[j] = c.globals[j] * s.inverse_bind[j];
}

template <int stage>
void BM_Baseline_Stage(benchmark::State& state) {
    const Setup& s = setup();
    const auto parents = s.skeleton.parents();
    std::vector<BaselineStages> crowd(std::size_t(state.range(0)));
    for (std::size_t i = 0; i < crowd.size(); ++i) {
        crowd[i].locals.resize(joint_count);
        crowd[i].globals.resize(joint_count);
        crowd[i].palette.resize(joint_count);
        crowd[i].time = std::fmod(0.37f * float(i), duration);
        baseline_sample(s, crowd[i]);
    }
    std::size_t before = allocations.load();
    for (auto _ : state) {
        for (BaselineStages& c : crowd) {
            if constexpr (stage == 0) {
                c.time += frame;
                if (c.time >= duration) c.time -= duration;
                baseline_sample(s, c);
                benchmark::DoNotOptimize(c.locals.data());
            } else if constexpr (stage == 1) {
                baseline_hierarchy(parents, c);
                benchmark::DoNotOptimize(c.globals.data());
            } else {
                baseline_palette(s, c);
                benchmark::DoNotOptimize(c.palette.data());
            }
        }
        benchmark::ClobberMemory();
    }
    report_per_joint(state, int(crowd.size()), allocations.load() - before);
}
void BM_Baseline_Stage_Sample(benchmark::State& state) { BM_Baseline_Stage<0>(state); }
void BM_Baseline_Stage_LocalToModel(benchmark::State& state) { BM_Baseline_Stage<1>(state); }
void BM_Baseline_Stage_Palette(benchmark::State& state) { BM_Baseline_Stage<2>(state); }

void BM_Baseline_Skinning(benchmark::State& state) {
    const Setup& s = setup();
    const std::vector<glm::mat4> palette = palette_at_half_second(s);
    std::vector<glm::vec3> out_p(vertex_count), out_n(vertex_count);
    std::size_t before = allocations.load();
    for (auto _ : state) {
        baseline_skin(s, palette, out_p, out_n);
        benchmark::DoNotOptimize(out_p.data());
        benchmark::DoNotOptimize(out_n.data());
        benchmark::ClobberMemory();
    }
    std::size_t after = allocations.load();
    state.counters["ns_per_vertex"] = benchmark::Counter(double(vertex_count), benchmark::Counter::kIsIterationInvariantRate |
                                                                                  benchmark::Counter::kInvert);
    state.counters["allocs_per_iter"] = double(after - before) / double(state.iterations());
}

// ---- skinning variants: positions only, tangents, 8 influences, interleaved buffers ----

// The bench mesh as a game engine lays it out: an interleaved vertex (position, normal,
// tangent with handedness) and, for 8 influences, the 4 of the bench mesh at half weight
// plus 4 neighbouring joints at the other half.
struct InterleavedVertex {
    glm::vec3 position, normal;
    glm::vec4 tangent;
};
struct Wide {
    std::vector<InterleavedVertex> vertices;
    std::vector<std::uint16_t> slots8;  // 8 a vertex
    std::vector<float> weights8;
};

const Wide& wide() {
    static const Wide w = [] {
        const Setup& s = setup();
        Wide w;
        for (int v = 0; v < vertex_count; ++v) {
            const glm::vec3 n = s.normals[v];
            const glm::vec3 t = glm::normalize(glm::cross(n, glm::vec3(0.3f, 1.0f, 0.2f)));
            w.vertices.push_back({s.positions[v], n, glm::vec4(t, v % 2 ? 1.0f : -1.0f)});
            for (int i = 0; i < 8; ++i) {
                const int j = s.slots[v][i % 4];
                w.slots8.push_back(std::uint16_t(i < 4 ? j : (j + 1) % joint_count));
                w.weights8.push_back(0.5f * s.weights[v][i % 4]);
            }
        }
        return w;
    }();
    return w;
}

SkinningStreams wide_streams(int influences, const Wide& w, std::vector<InterleavedVertex>& out, bool normals,
                             bool tangents) {
    SkinningStreams st;
    st.vertex_count = std::size_t(vertex_count);
    st.influences = influences;
    if (influences == 4) {  // the bench mesh's own packed u16vec4 / vec4
        st.joint_slots = &setup().slots[0].x;
        st.weights = &setup().weights[0].x;
    } else {
        st.joint_slots = w.slots8.data();
        st.weights = w.weights8.data();
    }
    st.positions = &w.vertices[0].position.x;
    st.out_positions = &out[0].position.x;
    st.positions_stride = st.out_positions_stride = sizeof(InterleavedVertex);
    if (normals) {
        st.normals = &w.vertices[0].normal.x;
        st.out_normals = &out[0].normal.x;
        st.normals_stride = st.out_normals_stride = sizeof(InterleavedVertex);
    }
    if (tangents) {
        st.tangents = &w.vertices[0].tangent.x;
        st.out_tangents = &out[0].tangent.x;
        st.tangents_stride = st.out_tangents_stride = sizeof(InterleavedVertex);
    }
    return st;
}

// The tutorial loop for the variants: Normals 0 positions only, 1 with normals, 2 with
// tangents too (through the blended mat3, handedness copied); `influences` 4 or 8.
template <int influences, int normals>
SINEW_BASELINE void baseline_skin_wide(const Wide& w, std::span<const glm::mat4> palette,
                                       std::span<InterleavedVertex> out) {
    const Setup& s = setup();
    for (int v = 0; v < vertex_count; ++v) {
        glm::mat4 skin;
        if constexpr (influences == 4) {
            const glm::u16vec4 j = s.slots[v];
            const glm::vec4 wt = s.weights[v];
            skin = palette[j.x] * wt.x + palette[j.y] * wt.y + palette[j.z] * wt.z + palette[j.w] * wt.w;
        } else {
            skin = palette[w.slots8[8 * v]] * w.weights8[8 * v];
            for (int i = 1; i < 8; ++i) skin += palette[w.slots8[8 * v + i]] * w.weights8[8 * v + i];
        }
        const InterleavedVertex& in = w.vertices[v];
        out[v].position = glm::vec3(skin * glm::vec4(in.position, 1.0f));
        if constexpr (normals >= 1) out[v].normal = glm::normalize(glm::mat3(skin) * in.normal);
        if constexpr (normals >= 2)
            out[v].tangent = glm::vec4(glm::normalize(glm::mat3(skin) * glm::vec3(in.tangent)), in.tangent.w);
    }
}

void report_skinning(benchmark::State& state, std::size_t allocs) {
    state.counters["ns_per_vertex"] = benchmark::Counter(double(vertex_count), benchmark::Counter::kIsIterationInvariantRate |
                                                                                  benchmark::Counter::kInvert);
    state.counters["allocs_per_iter"] = double(allocs) / double(state.iterations());
}

template <int influences, int normals>
void BM_Baseline_SkinningWide(benchmark::State& state) {
    const std::vector<glm::mat4> palette = palette_at_half_second(setup());
    const Wide& w = wide();
    std::vector<InterleavedVertex> out(vertex_count);
    std::size_t before = allocations.load();
    for (auto _ : state) {
        baseline_skin_wide<influences, normals>(w, palette, out);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    report_skinning(state, allocations.load() - before);
}

// Layout 0: the span members (packed); 1: streams over the interleaved vertex.
template <int influences, int normals, int layout>
void BM_Sinew_SkinningWide(benchmark::State& state) {
    const Setup& s = setup();
    const std::vector<glm::mat4> palette = palette_at_half_second(s);
    const Wide& w = wide();
    std::vector<InterleavedVertex> out(vertex_count);
    std::vector<glm::vec3> out_p(vertex_count);
    SkinningJob job{SkinningMethod::linear, palette, {}, s.slots, s.weights, s.positions, {}, out_p, {}};
    if (layout == 1) job.streams = wide_streams(influences, w, out, normals >= 1, normals >= 2);
    if (!job.validate()) return state.SkipWithError(job.problem());
    bool ok = true;
    std::size_t before = allocations.load();
    for (auto _ : state) {
        ok &= job.run();
        benchmark::DoNotOptimize(out.data());
        benchmark::DoNotOptimize(out_p.data());
        benchmark::ClobberMemory();
    }
    report_skinning(state, allocations.load() - before);
    if (!ok) state.SkipWithError("SkinningJob::run() returned false");
}

// Positions only (span layout) and the strided variants; the tutorial's loop for each.
BENCHMARK(BM_Baseline_SkinningWide<4, 0>)->Name("BM_Baseline_Skinning_PositionsOnly");
BENCHMARK(BM_Sinew_SkinningWide<4, 0, 0>)->Name("BM_Sinew_Skinning_PositionsOnly");
BENCHMARK(BM_Baseline_SkinningWide<4, 1>)->Name("BM_Baseline_Skinning_Interleaved");
BENCHMARK(BM_Sinew_SkinningWide<4, 1, 1>)->Name("BM_Sinew_Skinning_Interleaved");
BENCHMARK(BM_Baseline_SkinningWide<4, 2>)->Name("BM_Baseline_Skinning_Tangents");
BENCHMARK(BM_Sinew_SkinningWide<4, 2, 1>)->Name("BM_Sinew_Skinning_Tangents");
BENCHMARK(BM_Baseline_SkinningWide<8, 0>)->Name("BM_Baseline_Skinning8_PositionsOnly");
BENCHMARK(BM_Sinew_SkinningWide<8, 0, 1>)->Name("BM_Sinew_Skinning8_PositionsOnly");
BENCHMARK(BM_Baseline_SkinningWide<8, 1>)->Name("BM_Baseline_Skinning8");
BENCHMARK(BM_Sinew_SkinningWide<8, 1, 1>)->Name("BM_Sinew_Skinning8");
BENCHMARK(BM_Baseline_SkinningWide<8, 2>)->Name("BM_Baseline_Skinning8_Tangents");
BENCHMARK(BM_Sinew_SkinningWide<8, 2, 1>)->Name("BM_Sinew_Skinning8_Tangents");

BENCHMARK(BM_Baseline_SampleHierarchyPalette)->Arg(1)->Arg(1000);
BENCHMARK(BM_Sinew_SampleHierarchyPalette)->Arg(1)->Arg(1000);
BENCHMARK(BM_Baseline_Stage_Sample)->Arg(1)->Arg(1000);
BENCHMARK(BM_Sinew_Stage_Sample)->Arg(1)->Arg(1000);
BENCHMARK(BM_Baseline_Stage_LocalToModel)->Arg(1)->Arg(1000);
BENCHMARK(BM_Sinew_Stage_LocalToModel)->Arg(1)->Arg(1000);
BENCHMARK(BM_Baseline_Stage_Palette)->Arg(1)->Arg(1000);
BENCHMARK(BM_Sinew_Stage_Palette)->Arg(1)->Arg(1000);
BENCHMARK(BM_Sinew_Stage_FusedHierarchyPalette)->Arg(1)->Arg(1000);
BENCHMARK(BM_Sinew_SampleHierarchyPalette_Runtime)->Arg(1)->Arg(1000);
BENCHMARK(BM_Sinew_Stage_Sample_Runtime)->Arg(1)->Arg(1000);
BENCHMARK(BM_Baseline_Skinning);
BENCHMARK(BM_Sinew_Skinning);
// The same job capped at AVX2 + FMA (force_isa), so that one run shows what the widest level
// gains over the one below it.
void BM_Sinew_Skinning_AtAvx2(benchmark::State& state) {
    if (!isa_available(Isa::avx2)) return state.SkipWithError("no AVX2 + FMA here");
    force_isa(Isa::avx2);
    BM_Sinew_Skinning(state);
    force_isa(Isa::automatic);
}
BENCHMARK(BM_Sinew_Skinning_AtAvx2);

// Keeps the console output and remembers each run's CPU time (the median when aggregates are
// reported), so the ratios can be printed from the same run. CPU time, not wall time, so a
// busy machine (other builds preempting the benchmark) does not skew the ratio.
class RatioReporter : public sinew::bench::ErrorCountingReporter {
public:
    std::map<std::string, double> time;  // name without the aggregate suffix -> ns per iteration
    std::map<std::string, std::string> kind;

    void ReportRuns(const std::vector<Run>& runs) override {
        ErrorCountingReporter::ReportRuns(runs);
        for (const Run& r : runs) {
            if (r.error_occurred) continue;
            std::string name = r.run_name.str();
            bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
            bool single = r.run_type == Run::RT_Iteration;
            if (median || (single && !kind.count(name))) {
                time[name] = r.GetAdjustedCPUTime();
                kind[name] = median ? "median" : "single run";
            }
        }
    }
};

void print_ratio(const RatioReporter& r, const std::string& base, const std::string& mine, const char* what) {
    auto b = r.time.find(base), m = r.time.find(mine);
    if (b == r.time.end() || m == r.time.end() || m->second <= 0) return;
    std::printf("%-48s %6.2fx  (%s: baseline %.0f, sinew %.0f per iteration)\n", what, b->second / m->second,
                r.kind.at(mine).c_str(), b->second, m->second);
}

// ---- before timing: both ways must give the same answer ----

// Largest |a - b| over the components of two matrix lists.
float max_difference(std::span<const glm::mat4> a, std::span<const glm::mat4> b) {
    float d = 0.0f;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) d = sinew::test::worse(d, std::abs(a[i][c][r] - b[i][c][r]));
    return d;
}

// Over 8 characters and 150 frames each (past a loop), sinew's palette against the tutorial's;
// then both skinnings of the 0.5 s palette: positions against each other, sinew's normals
// against the exact inverse transpose of the blended matrix (in double). Every job must pass
// validate(). Prints what it found; false when anything is off by more than 1e-5.
bool check_agreement() {
    const Setup& s = setup();
    constexpr float tolerance = 1e-5f;
    bool ok = true;
    float palette_error = 0.0f;
    for (int i = 0; i < 8 && ok; ++i) {
        Character c;
        c.context.bind(s.clip);
        c.locals = Pose(s.skeleton);
        c.models.resize(joint_count);
        c.palette.resize(joint_count);
        BaselineCharacter b;
        b.globals.resize(joint_count);
        b.palette.resize(joint_count);
        c.time = b.time = std::fmod(0.37f * float(i), duration);
        for (int f = 0; f < 150; ++f) {
            c.time = b.time = std::fmod(c.time + frame, duration);
            if (!sinew_step(s, c)) {
                std::fprintf(stderr, "check: a sinew job refused the bench input\n");
                return false;
            }
            baseline_step(s, s.skeleton.parents(), b);
            palette_error = std::max(palette_error, max_difference(c.palette, b.palette));
            // The standalone palette job (mat4 and GPU rows) gives the fused pass's matrices.
            std::vector<glm::mat4> alone(joint_count);
            std::vector<AffineRows> rows(joint_count);
            if (!PaletteJob{c.models, s.palette_joints, s.inverse_bind, alone, rows, {}}.run()) return false;
            for (int j = 0; j < joint_count; ++j)
                palette_error = sinew::test::worse(
                    sinew::test::worse(palette_error, max_difference(std::span(alone).subspan(j, 1), std::span(c.palette).subspan(j, 1))),
                    max_difference(std::vector<glm::mat4>{from_rows(rows[j])}, std::span(c.palette).subspan(j, 1)));
        }
    }
    {
        Character c;
        c.context.bind(s.clip);
        c.locals = Pose(s.skeleton);
        c.models.resize(joint_count);
        c.palette.resize(joint_count);
        if (!SamplingJob{&s.clip, 0.0f, Wrap::loop, &c.context, s.skeleton.rest(), c.locals}.validate() ||
            !fused_job(s, c).validate() || !LocalToModelJob{&s.skeleton, c.locals, c.models}.validate() ||
            !PaletteJob{c.models, s.palette_joints, s.inverse_bind, c.palette, {}, {}}.validate()) {
            std::fprintf(stderr, "check failed: a job's validate() refused the bench input\n");
            return false;
        }
    }
    std::printf("check: palette, sinew vs tutorial over 8 characters x 150 frames: max |difference| %.2e\n",
                double(palette_error));
    if (!(palette_error <= tolerance)) {
        std::fprintf(stderr, "check failed: the palettes differ by %.2e (> %.0e)\n", double(palette_error),
                     double(tolerance));
        ok = false;
    }

    const std::vector<glm::mat4> palette = palette_at_half_second(s);
    std::vector<glm::vec3> sp(vertex_count), sn(vertex_count), bp(vertex_count), bn(vertex_count);
    const SkinningJob job{SkinningMethod::linear, palette, {}, s.slots, s.weights, s.positions, s.normals, sp, sn};
    if (!job.validate() || !job.run()) {
        std::fprintf(stderr, "check failed: SkinningJob refused the bench input\n");
        return false;
    }
    baseline_skin(s, palette, bp, bn);
    float position_error = 0.0f, normal_error = 0.0f, length_error = 0.0f, tutorial_normal_error = 0.0f;
    for (int v = 0; v < vertex_count; ++v) {
        for (int k = 0; k < 3; ++k) position_error = std::max(position_error, std::abs(sp[v][k] - bp[v][k]));
        const glm::u16vec4 j = s.slots[v];
        const glm::dvec4 w(s.weights[v]);
        glm::dmat3 blended(0.0);
        for (int i = 0; i < 4; ++i) blended += glm::dmat3(glm::mat3(palette[j[i]])) * w[i];
        const glm::dvec3 exact = glm::normalize(glm::transpose(glm::inverse(blended)) * glm::dvec3(s.normals[v]));
        for (int k = 0; k < 3; ++k) {
            normal_error = std::max(normal_error, float(std::abs(double(sn[v][k]) - exact[k])));
            tutorial_normal_error = std::max(tutorial_normal_error, float(std::abs(double(bn[v][k]) - exact[k])));
        }
        length_error = std::max(length_error, std::abs(glm::length(sn[v]) - 1.0f));
    }
    std::printf("check: skinning %d vertices: positions vs tutorial max |difference| %.2e, normals vs exact "
                "inverse transpose %.2e (the tutorial's mat3 normals: %.2e), | |n| - 1 | %.2e\n",
                vertex_count, double(position_error), double(normal_error), double(tutorial_normal_error),
                double(length_error));
    if (!(position_error <= tolerance && normal_error <= tolerance && length_error <= tolerance)) {
        std::fprintf(stderr, "check failed: skinning is off by more than %.0e\n", double(tolerance));
        ok = false;
    }
    // The strided variants against the tutorial loop (positions and tangents), the exact
    // inverse transpose (normals) and the sign of the blend's determinant (handedness).
    const Wide& w = wide();
    for (int influences : {4, 8}) {
        std::vector<InterleavedVertex> got(vertex_count), want(vertex_count);
        SkinningJob strided{SkinningMethod::linear, palette, {}, {}, {}, {}, {}, {}, {},
                            wide_streams(influences, w, got, true, true)};
        if (!strided.validate() || !strided.run()) {
            std::fprintf(stderr, "check failed: the strided SkinningJob refused the bench input: %s\n",
                         strided.problem() ? strided.problem() : "run() returned false");
            return false;
        }
        if (influences == 4)
            baseline_skin_wide<4, 2>(w, palette, want);
        else
            baseline_skin_wide<8, 2>(w, palette, want);
        float p_err = 0.0f, n_err = 0.0f, t_err = 0.0f;
        for (int v = 0; v < vertex_count; ++v) {
            glm::dmat3 blended(0.0);
            for (int i = 0; i < influences; ++i) {
                const int j = influences == 4 ? s.slots[v][i] : w.slots8[8 * v + i];
                const double wt = influences == 4 ? s.weights[v][i] : w.weights8[8 * v + i];
                blended += glm::dmat3(glm::mat3(palette[j])) * wt;
            }
            const glm::dvec3 exact = glm::normalize(glm::transpose(glm::inverse(blended)) * glm::dvec3(w.vertices[v].normal));
            for (int k = 0; k < 3; ++k) {
                p_err = std::max(p_err, std::abs(got[v].position[k] - want[v].position[k]));
                n_err = std::max(n_err, float(std::abs(double(got[v].normal[k]) - exact[k])));
                t_err = std::max(t_err, std::abs(got[v].tangent[k] - want[v].tangent[k]));
            }
            // A few bench blends fold over (det < 0, no mirror in the palette): there the
            // handedness flips with the normal, which the tutorial loop does not do.
            const double det = glm::determinant(blended);
            if (got[v].tangent.w != (det < 0.0 ? -want[v].tangent.w : want[v].tangent.w) && std::abs(det) > 1e-6)
                t_err = 1.0f;
        }
        std::printf("check: strided skinning, %d influences with tangents: positions %.2e, normals vs exact %.2e, "
                    "tangents %.2e\n",
                    influences, double(p_err), double(n_err), double(t_err));
        if (!(p_err <= tolerance && n_err <= tolerance && t_err <= tolerance)) {
            std::fprintf(stderr, "check failed: strided skinning is off by more than %.0e\n", double(tolerance));
            ok = false;
        }
    }
    return ok;
}

// The runtime clips' sizes and errors: the bench clip (lossless, and at the default tolerance
// without key reduction) in bytes per key, and the CMU captures of assimp-testmodels against
// raw float keys (40 bytes per animated joint per frame), with key reduction. false when an
// error is over its tolerance (or a file is missing).
bool check_runtime_clips() {
    const Setup& s = setup();
    const double keys = double(3 * joint_count * key_count);
    const CompressedClip lossless = [&] {
        CompressionSettings settings;
        settings.lossless = true;
        return compress_clip(s.clip, s.skeleton, settings);
    }();
    const ClipError lossless_error = measure_clip_error(s.clip, lossless, s.skeleton);
    const ClipError error = measure_clip_error(s.clip, runtime_clip(), s.skeleton);
    std::printf("runtime clip, bench clip (%d joints x 3 tracks x %d keys): lossless %.2f bytes per key (max error "
                "%.2e); default tolerance %.2e: %.2f bytes per key, max error %.2e, p99 %.2e\n",
                joint_count, key_count, double(lossless.bytes()) / keys, double(lossless_error.max),
                double(runtime_clip().tolerance()), double(runtime_clip().bytes()) / keys, double(error.max),
                double(error.p99));
    bool ok = error.max <= runtime_clip().tolerance() && lossless_error.max <= 1e-6f;
    for (const char* file : {"BVH/01_01.bvh", "BVH/01_03.bvh", "BVH/Boxing_Toes.bvh"}) {
        Model model;
        try {
            model = sinew::import::load(std::string(SINEW_ASSIMP_MODELS) + "/" + file);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "check failed: %s\n", e.what());
            return false;
        }
        for (const Clip& clip : model.clips) {
            std::size_t animated = 0, frames = 0;
            for (std::size_t j = 0; j < clip.joint_count(); ++j) {
                const std::size_t n = std::max({clip.translation(j).size(), clip.rotation(j).size(), clip.scale(j).size()});
                animated += n > 0;
                frames = std::max(frames, n);
            }
            const double raw = 40.0 * double(animated) * double(frames);
            // The default tolerance, then ACL's published one (0.05 cm on 1.8 m) for comparison.
            for (const float tolerance : {CompressionSettings{}.tolerance, 2.8e-4f}) {
                CompressionSettings settings;
                settings.reduce_keys = true;
                settings.tolerance = tolerance;
                const CompressedClip c = compress_clip(clip, model.skeleton, settings);
                const ClipError e = measure_clip_error(clip, c, model.skeleton);
                std::printf("runtime clip, %s: %zu animated joints x %zu frames, raw %.2f MB, float clip %.2f MB, "
                            "runtime %.3f MB at %.1e of the height (keys reduced): %.2f : 1, max error %.2e "
                            "(tolerance %.2e), p99 %.2e\n",
                            file, animated, frames, raw / 1e6, double(clip.key_bytes() + clip.header_bytes()) / 1e6,
                            double(c.bytes()) / 1e6, double(tolerance), raw / double(c.bytes()), double(e.max),
                            double(c.tolerance()), double(e.p99));
                ok &= e.max <= c.tolerance();
            }
        }
    }
    if (!ok) std::fprintf(stderr, "check failed: a runtime clip's error is over its tolerance\n");
    return ok;
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    setup();
    if (!check_agreement() || !check_runtime_clips()) return 1;
    std::printf("linear skinning runs at %s (active_isa())\n", isa_name(active_isa()));
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    std::printf("\nspeedup over the tutorial way (baseline time / sinew time):\n");
    print_ratio(reporter, "BM_Baseline_SampleHierarchyPalette/1", "BM_Sinew_SampleHierarchyPalette/1",
                "sample+hierarchy+palette, 1 character");
    print_ratio(reporter, "BM_Baseline_SampleHierarchyPalette/1000", "BM_Sinew_SampleHierarchyPalette/1000",
                "sample+hierarchy+palette, 1000 characters");
    for (const char* n : {"1", "1000"}) {
        print_ratio(reporter, std::string("BM_Baseline_SampleHierarchyPalette/") + n,
                    std::string("BM_Sinew_SampleHierarchyPalette_Runtime/") + n,
                    (std::string("  on the runtime clip, ") + n + (n[1] ? " characters" : " character")).c_str());
        print_ratio(reporter, std::string("BM_Baseline_Stage_Sample/") + n, std::string("BM_Sinew_Stage_Sample_Runtime/") + n,
                    (std::string("  stage Sample on the runtime clip, ") + n + (n[1] ? " characters" : " character")).c_str());
    }
    for (const char* stage : {"Sample", "LocalToModel", "Palette"})
        for (const char* n : {"1", "1000"})
            print_ratio(reporter, std::string("BM_Baseline_Stage_") + stage + "/" + n,
                        std::string("BM_Sinew_Stage_") + stage + "/" + n,
                        (std::string("  stage ") + stage + ", " + n + (n[1] ? " characters" : " character")).c_str());
    print_ratio(reporter, "BM_Baseline_Skinning", "BM_Sinew_Skinning", "skinning 10,000 vertices");
    print_ratio(reporter, "BM_Baseline_Skinning", "BM_Sinew_Skinning_AtAvx2", "  skinning, capped at avx2");
    for (const char* variant : {"_PositionsOnly", "_Interleaved", "_Tangents", "8_PositionsOnly", "8", "8_Tangents"})
        print_ratio(reporter, std::string("BM_Baseline_Skinning") + variant, std::string("BM_Sinew_Skinning") + variant,
                    (std::string("  skinning") + variant).c_str());
    std::printf("clip: %zu key bytes + %zu header bytes for %zu keys = %.2f bytes per key\n", setup().clip.key_bytes(),
                setup().clip.header_bytes(), std::size_t(3 * joint_count * key_count),
                double(setup().clip.key_bytes()) / double(3 * joint_count * key_count));
    benchmark::Shutdown();
    return reporter.exit_code();
}
