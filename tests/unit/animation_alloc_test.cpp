// No per-frame allocation in the runtime jobs: every operator new of this test binary is
// counted (plain, array, aligned and nothrow forms), and a window of warm frames over
// sampling, blending, cross-fade, local-to-model (whole, a joint range, the palette fused), the
// palette job (every output), dual quaternions, skinning (both methods, with and without
// normals), the Animator (on float and runtime clips), sampling a runtime clip (CompressedClip,
// keys reduced) and the retargeting job must count zero. One allocation fails the
// test, which checks its own counter first.
#include <sinew/animation/animator.hpp>
#include <sinew/animation/blending.hpp>
#include <sinew/animation/clip.hpp>
#include <sinew/animation/compressed_clip.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/model.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/retarget.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/skinning.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "../alloc_counter.hpp"

using namespace sinew::animation;

namespace {

constexpr int joints = 24;

// A root and two chains; clip 0 linear on shared times, clip 1 mixes step, cubic and tracks of
// their own times (the sampler's general path), clip 2 animates a few joints only.
Model make_model() {
    std::vector<std::string> names{"root"};
    std::vector<std::int32_t> parents{-1};
    std::vector<Transform> rest{Transform{}};
    for (int j = 1; j < joints; ++j) {
        names.push_back("j" + std::to_string(j));
        parents.push_back(j == 12 ? 0 : j - 1);
        rest.push_back({{0.0f, 0.2f, 0.0f}, glm::angleAxis(0.1f * float(j), glm::vec3(0, 0, 1)), glm::vec3(1.0f)});
    }
    Model model;
    model.skeleton = Skeleton(names, parents, rest);
    std::vector<float> times;
    for (int k = 0; k < 31; ++k) times.push_back(float(k) / 30.0f);
    for (int c = 0; c < 3; ++c) {
        Clip clip("clip" + std::to_string(c), 1.0f, joints);
        for (int j = 0; j < joints; ++j) {
            if (c == 2 && j % 5 != 0) continue;
            std::vector<glm::vec3> t, s;
            std::vector<glm::quat> r;
            for (float time : times) {
                const float a = 6.0f * time + 0.3f * float(j);
                t.push_back({0.05f * std::sin(a), 0.2f, 0.0f});
                r.push_back(glm::angleAxis(0.8f * std::sin(a), glm::normalize(glm::vec3(1.0f, std::cos(a), 0.5f))));
                s.push_back(glm::vec3(1.0f + 0.1f * std::sin(a)));
            }
            if (c == 1 && j % 3 == 1) {
                std::vector<glm::vec3> cubic;
                for (const glm::vec3& v : t) cubic.insert(cubic.end(), {glm::vec3(0.1f), v, glm::vec3(-0.1f)});
                clip.set_translation(j, times, cubic, Interpolation::cubic);
                clip.set_rotation(j, times, r, Interpolation::step);
                std::vector<float> fewer(times.begin(), times.begin() + 7);
                clip.set_scale(j, fewer, std::span(s).first(7));
            } else {
                clip.set_translation(j, times, t);
                clip.set_rotation(j, times, r);
                clip.set_scale(j, times, s);
            }
        }
        model.clips.push_back(std::move(clip));
    }
    SkinnedMesh mesh;
    for (int v = 0; v < 37; ++v) {  // not a multiple of 4 or 8: the padded tail block too
        mesh.positions.push_back({0.01f * float(v), 0.1f * float(v % 7), 0.0f});
        mesh.normals.push_back(glm::normalize(glm::vec3(1.0f, 0.1f * float(v), 0.3f)));
        mesh.joint_slots.push_back({std::uint16_t(v % joints), std::uint16_t((v + 1) % joints), std::uint16_t(0),
                                    std::uint16_t((v * 7) % joints)});
        mesh.weights.push_back({0.4f, 0.3f, 0.2f, 0.1f});
    }
    for (int j = 0; j < joints; ++j) {
        mesh.joints.push_back(std::uint16_t(j));
        mesh.inverse_bind.push_back(glm::mat4(1.0f));
    }
    model.meshes.push_back(std::move(mesh));
    return model;
}

// One frame of everything, at time t; false when a job refused its input.
struct Frame {
    const Model& model;
    SamplingContext walk, run, partial;
    Pose a, b, c, blended, faded;
    std::vector<float> mask;
    std::vector<glm::mat4> models, palette;
    std::vector<AffineRows> rows;
    std::vector<glm::mat3> normals;
    std::vector<DualQuat> dqs;
    std::vector<glm::vec3> out_p, out_n;
    // The strided layout: an interleaved vertex of 12 floats (position, normal, tangent, 2
    // spare) and 8 influences a vertex (the mesh's 4, then 4 of weight 0).
    std::vector<float> interleaved, interleaved_out;
    std::vector<std::uint16_t> slots8;
    std::vector<float> weights8;
    Animator animator;
    // The runtime clips, keys reduced: sampled directly and through an Animator.
    std::vector<CompressedClip> runtime;
    SamplingContext runtime_walk;
    Animator runtime_animator;

    static std::vector<CompressedClip> compress_all(const Model& m) {
        CompressionSettings settings;
        settings.reduce_keys = true;
        std::vector<CompressedClip> out;
        for (const Clip& c : m.clips) out.push_back(compress_clip(c, m.skeleton, settings));
        return out;
    }

    explicit Frame(const Model& m)
        : model(m),
          walk(m.clips[0]),
          run(m.clips[1]),
          partial(m.clips[2]),
          a(m.skeleton),
          b(m.skeleton),
          c(m.skeleton),
          blended(m.skeleton),
          faded(m.skeleton),
          mask(joints),
          models(joints),
          palette(joints),
          rows(joints),
          normals(joints),
          dqs(joints),
          out_p(m.meshes[0].vertex_count()),
          out_n(m.meshes[0].vertex_count()),
          animator(m),
          runtime(compress_all(m)),
          runtime_walk(runtime[0]),
          runtime_animator(m, {}, runtime) {
        for (int j = 0; j < joints; ++j) mask[std::size_t(j)] = j < 12 ? 1.0f : 0.25f;
        const SkinnedMesh& mesh = m.meshes[0];
        const std::size_t n = mesh.vertex_count();
        interleaved.assign(12 * n, 0.0f);
        interleaved_out.assign(12 * n, 0.0f);
        slots8.assign(8 * n, 0);
        weights8.assign(8 * n, 0.0f);
        for (std::size_t v = 0; v < n; ++v) {
            for (int i = 0; i < 3; ++i) {
                interleaved[12 * v + std::size_t(i)] = mesh.positions[v][i];
                interleaved[12 * v + 3 + std::size_t(i)] = mesh.normals[v][i];
            }
            interleaved[12 * v + 6] = 1.0f;  // a tangent along x (not orthogonal: fine here)
            interleaved[12 * v + 9] = 1.0f;
            for (int i = 0; i < 4; ++i) {
                slots8[8 * v + std::size_t(i)] = mesh.joint_slots[v][i];
                weights8[8 * v + std::size_t(i)] = mesh.weights[v][i];
            }
        }
    }

    SkinningStreams streams(bool with_normals, bool with_tangents) {
        SkinningStreams s;
        s.vertex_count = model.meshes[0].vertex_count();
        s.influences = 8;
        s.joint_slots = slots8.data();
        s.weights = weights8.data();
        s.positions = interleaved.data();
        s.out_positions = interleaved_out.data();
        s.positions_stride = s.out_positions_stride = 12 * sizeof(float);
        if (with_normals) {
            s.normals = interleaved.data() + 3;
            s.out_normals = interleaved_out.data() + 3;
            s.normals_stride = s.out_normals_stride = 12 * sizeof(float);
        }
        if (with_tangents) {
            s.tangents = interleaved.data() + 6;
            s.out_tangents = interleaved_out.data() + 6;
            s.tangents_stride = s.out_tangents_stride = 12 * sizeof(float);
        }
        return s;
    }

    bool operator()(float t) {
        const auto rest = model.skeleton.rest();
        const SkinnedMesh& mesh = model.meshes[0];
        bool ok = SamplingJob{&model.clips[0], t, Wrap::loop, &walk, rest, a.joints}.run();
        ok &= SamplingJob{&model.clips[1], 1.7f * t, Wrap::clamp, &run, rest, b.joints}.run();
        ok &= SamplingJob{&model.clips[2], 1.0f - t, Wrap::loop, &partial, rest, c.joints}.run();  // backwards
        const BlendLayer layers[] = {{a.joints, 0.6f, {}}, {b.joints, 0.4f, mask}};
        const AdditiveLayer additive[] = {{c.joints, rest, 0.5f, mask}};
        ok &= BlendingJob{layers, additive, rest, blended.joints}.run();
        ok &= CrossFadeJob{a.joints, blended.joints, t, 0.5f, faded.joints}.run();
        ok &= LocalToModelJob{&model.skeleton, faded.joints, models}.run();
        LocalToModelJob range{&model.skeleton, faded.joints, models};
        range.from = 12;
        range.to = 20;
        ok &= range.run();
        ok &= PaletteJob{models, mesh.joints, mesh.inverse_bind, palette, rows, normals}.run();
        LocalToModelJob fused{&model.skeleton, faded.joints, models};  // the palette in the same pass
        fused.inverse_bind = mesh.inverse_bind;  // the mesh's slots are the skeleton's joints
        fused.palette = palette;
        fused.rows = rows;
        ok &= fused.run();
        ok &= to_dual_quaternions(palette, dqs);
        SkinningJob skin{SkinningMethod::linear, palette, {}, mesh.joint_slots, mesh.weights, mesh.positions,
                         mesh.normals, out_p, out_n};
        ok &= skin.run();
        skin.normals = {};
        ok &= skin.run();
        skin.method = SkinningMethod::dual_quaternion;
        skin.dual_quaternions = dqs;
        skin.normals = mesh.normals;
        ok &= skin.run();
        for (const bool tangents : {false, true}) {  // strided, 8 influences, and positions only
            SkinningJob strided{SkinningMethod::linear, palette, dqs, {}, {}, {}, {}, {}, {}, streams(true, tangents)};
            ok &= strided.validate();
            ok &= strided.run();
            strided.method = SkinningMethod::dual_quaternion;
            ok &= strided.run();
        }
        ok &= SkinningJob{SkinningMethod::linear, palette, {}, {}, {}, {}, {}, {}, {}, streams(false, false)}.run();
        AnimatorInput input;
        input.base = {0, t, Wrap::loop};
        input.target = {1, 2.0f * t, Wrap::loop};
        input.fade_elapsed = t;
        input.fade_duration = 0.4f;
        input.layer = {2, t, Wrap::clamp};
        input.layer_mask = mask;
        input.layer_weight = 0.7f;
        animator.update(input);
        runtime_animator.update(input);
        input.base.clip = 7;  // out of range: the rest pose
        animator.update(input);
        ok &= SamplingJob{nullptr, t, Wrap::loop, &runtime_walk, rest, a.joints, &runtime[0]}.run();
        return ok;
    }
};

}  // namespace

// The counter itself: two allocations, kept through volatile pointers so that the compiler
// may not elide the new/delete pairs.
TEST(NoFrameAllocation, CounterSeesEachAllocation) {
    static int* volatile one;
    static int* volatile four;
    allocations = 0;
    counting = true;
    one = new int(3);
    four = new (std::nothrow) int[4];
    counting = false;
    delete one;
    delete[] four;
    EXPECT_EQ(allocations.load(), 2);
}

TEST(NoFrameAllocation, RuntimeJobsAndAnimator) {
    const Model model = make_model();
    Frame frame(model);
    ASSERT_TRUE(frame(0.0f));  // warm: any lazy set-up happens here, outside the window
    allocations = 0;
    counting = true;
    bool ok = true;
    for (int i = 1; i <= 120; ++i) ok &= frame(float(i) / 60.0f);  // two loops, a jump back at each wrap
    counting = false;
    EXPECT_TRUE(ok);
    EXPECT_EQ(allocations.load(), 0) << "allocations over 120 frames of the runtime jobs";
}

// Retargeting at run time (issue 17): the job onto a copy of the skeleton twice the size, every
// translation animated (the path that carries a source's moving bones across).
TEST(NoFrameAllocation, RetargetJob) {
    const Model model = make_model();
    const Skeleton& s = model.skeleton;
    std::vector<Transform> rest(s.rest().begin(), s.rest().end());
    for (Transform& t : rest) t.translation *= 2.0f;
    const Skeleton big(std::vector<std::string>(s.names().begin(), s.names().end()),
                       std::vector<std::int32_t>(s.parents().begin(), s.parents().end()), rest);
    JointMap map;
    for (std::size_t j = 0; j < s.size(); ++j) map.pairs.push_back({s.name(j), s.name(j)});
    const Retargeter retargeter(s, big, map);
    RetargetContext context(retargeter);
    SamplingContext sampling(model.clips[0]);
    Pose source(s), target(big);
    auto frame = [&](float t) {
        return SamplingJob{&model.clips[0], t, Wrap::loop, &sampling, s.rest(), source.joints}.run() &&
               RetargetJob{&retargeter, &context, source.joints, target.joints}.run();
    };
    ASSERT_TRUE(frame(0.0f));
    allocations = 0;
    counting = true;
    bool ok = true;
    for (int i = 1; i <= 120; ++i) ok &= frame(float(i) / 60.0f);
    counting = false;
    EXPECT_TRUE(ok);
    EXPECT_EQ(allocations.load(), 0) << "allocations over 120 frames of RetargetJob";
}
