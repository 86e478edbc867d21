// Runtime clips (CompressedClip): the builder's error bound, the lossless setting, the cursor,
// joint tolerances, sizes, and bad input.
#include <sinew/animation/animator.hpp>
#include <sinew/animation/compressed_clip.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/isa.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/demo/character.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace sinew;
using namespace sinew::animation;

namespace {

// A chain of 12 joints 0.15 apart, every track animated over 2 s at 30 keys a second; joint 3
// steps its rotation, joint 5 has cubic translations, joint 7 its own key times.
struct Rig {
    Skeleton skeleton;
    Clip clip;
};

// A chain of n joints j0, j1, ... along +y, `bone` apart.
Skeleton chain(int n, float bone) {
    std::vector<std::string> names;
    std::vector<std::int32_t> parents;
    std::vector<Transform> rest;
    for (int j = 0; j < n; ++j) {
        names.push_back("j" + std::to_string(j));
        parents.push_back(j - 1);
        rest.push_back({{0.0f, j ? bone : 0.0f, 0.0f}, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    }
    return Skeleton(names, parents, rest);
}

Rig make_rig() {
    Rig rig;
    const int n = 12;
    rig.skeleton = chain(n, 0.15f);
    rig.clip = Clip("rig", 2.0f, std::size_t(n));
    std::vector<float> times, own;
    for (int k = 0; k <= 60; ++k) times.push_back(float(k) / 30.0f);
    for (int k = 0; k <= 25; ++k) own.push_back(0.08f * float(k));
    for (int j = 0; j < n; ++j) {
        const std::vector<float>& ts = j == 7 ? own : times;
        std::vector<glm::vec3> t, s, cubic;
        std::vector<glm::quat> r;
        for (float time : ts) {
            const float a = 3.0f * time + 0.4f * float(j);
            t.push_back({0.01f * std::sin(a), 0.15f + 0.01f * std::cos(a), 0.004f * std::sin(2 * a)});
            r.push_back(glm::angleAxis(0.7f * std::sin(a), glm::normalize(glm::vec3(std::cos(a), 1.0f, 0.3f))));
            s.push_back(glm::vec3(1.0f + 0.03f * std::sin(a)));
            cubic.insert(cubic.end(), {glm::vec3(0.02f), t.back(), glm::vec3(-0.01f)});
        }
        if (j == 5)
            rig.clip.set_translation(std::size_t(j), ts, cubic, Interpolation::cubic);
        else
            rig.clip.set_translation(std::size_t(j), ts, t);
        rig.clip.set_rotation(std::size_t(j), ts, r, j == 3 ? Interpolation::step : Interpolation::linear);
        rig.clip.set_scale(std::size_t(j), ts, s);
    }
    return rig;
}

std::vector<Transform> sample(const Clip* clip, const CompressedClip* compressed, const Skeleton& s, float t,
                              SamplingContext& context) {
    std::vector<Transform> out(s.size());
    EXPECT_TRUE((SamplingJob{clip, t, Wrap::loop, &context, s.rest(), out, compressed}.run()));
    return out;
}

// The largest component difference; infinite where either side is NaN (std::max would skip it).
float largest_difference(const std::vector<Transform>& a, const std::vector<Transform>& b) {
    float d = 0.0f;
    auto take = [&](float x, float y) {
        const float e = std::abs(x - y);
        if (!(e <= d)) d = std::isnan(e) ? std::numeric_limits<float>::infinity() : e;
    };
    for (std::size_t j = 0; j < a.size(); ++j) {
        for (int c = 0; c < 3; ++c) take(a[j].translation[c], b[j].translation[c]), take(a[j].scale[c], b[j].scale[c]);
        for (int c = 0; c < 4; ++c) take(a[j].rotation[c], b[j].rotation[c]);
    }
    return d;
}

CompressionSettings lossless_settings() {
    CompressionSettings s;
    s.lossless = true;
    return s;
}

}  // namespace

TEST(RuntimeClip, WithinTheToleranceAndSmaller) {
    const Rig rig = make_rig();
    for (const bool reduce : {false, true}) {
        CompressionSettings settings;
        settings.reduce_keys = reduce;
        const CompressedClip c = compress_clip(rig.clip, rig.skeleton, settings);
        const ClipError e = measure_clip_error(rig.clip, c, rig.skeleton);
        EXPECT_FLOAT_EQ(c.tolerance(), 5.6e-5f * bind_pose_height(rig.skeleton));
        EXPECT_NEAR(bind_pose_height(rig.skeleton), 11 * 0.15f, 1e-5f);
        EXPECT_LE(e.max, c.tolerance()) << "reduce " << reduce;
        EXPECT_LE(e.p99, e.max);
        EXPECT_GT(e.max, 0.0f);  // it did quantize
        EXPECT_GE(e.samples, 2u * 61u - 1u);  // every key time and the midpoints between
        // Measured 0.58 of the float clip: the chain's upper rotations swing 1.6 m of joints
        // below them and need 16 bits or floats at 0.01 cm (see docs/DESIGN.md).
        EXPECT_LT(double(c.bytes()), 0.65 * double(rig.clip.key_bytes() + rig.clip.header_bytes())) << "reduce " << reduce;
    }
}

TEST(RuntimeClip, ErrorReportFindsAMovedKey) {
    // The report against a clip that differs from the source by a known amount at one key.
    Rig rig = make_rig();
    const CompressedClip lossless = compress_clip(rig.clip, rig.skeleton, lossless_settings());
    EXPECT_LT(measure_clip_error(rig.clip, lossless, rig.skeleton).max, 1e-6f);
    Clip moved = rig.clip;
    const TrackView<glm::vec3> root = rig.clip.translation(0);
    std::vector<float> times(root.times.begin(), root.times.end());
    std::vector<glm::vec3> values(root.values.begin(), root.values.end());
    values[30].x += 0.01f;  // key 30 (1 s) moves 1 cm: every joint's vertices move with the root
    moved.set_translation(0, times, values);
    const ClipError e = measure_clip_error(moved, lossless, rig.skeleton);
    EXPECT_NEAR(e.max, 0.01f, 1e-5f);
    EXPECT_NEAR(e.worst_time, 1.0f, 1e-6f);
    // Only the samples within one key of 1 s differ: the 99th percentile sits below.
    EXPECT_LT(e.p99, e.max);
}

TEST(RuntimeClip, LosslessSamplesAsTheClip) {
    // Linear, step, cubic and own-times tracks, and the demo character's clips: the lossless
    // runtime clip gives the float clip's pose.
    const Rig rig = make_rig();
    const Model demo = demo::make_character();
    struct Case {
        const Clip* clip;
        const Skeleton* skeleton;
    };
    std::vector<Case> cases{{&rig.clip, &rig.skeleton}};
    for (const Clip& c : demo.clips) cases.push_back({&c, &demo.skeleton});
    for (const Case& k : cases) {
        const CompressedClip c = compress_clip(*k.clip, *k.skeleton, lossless_settings());
        EXPECT_TRUE(c.lossless());
        SamplingContext a(*k.clip), b(c);
        float worst = 0.0f;
        for (int f = -3; f < 200; ++f) {
            const float t = float(f) * k.clip->duration() / 180.0f;
            worst = std::max(worst, largest_difference(sample(k.clip, nullptr, *k.skeleton, t, a),
                                                       sample(nullptr, &c, *k.skeleton, t, b)));
        }
        EXPECT_LE(worst, 2e-7f) << k.clip->name();
    }
}

TEST(RuntimeClip, CursorPlaysForwardAsAFreshContext) {
    // Forward play at 1/60 s, past a loop, with one context against a fresh one each time:
    // the cursor must not change the pose (reduced keys: the key mask path).
    const Rig rig = make_rig();
    CompressionSettings settings;
    settings.reduce_keys = true;
    const CompressedClip c = compress_clip(rig.clip, rig.skeleton, settings);
    EXPECT_LT(c.stored_keys(), rig.clip.key_count(Channel::translation) + rig.clip.key_count(Channel::rotation) +
                                   rig.clip.key_count(Channel::scale));
    SamplingContext playing(c);
    for (int f = 0; f < 200; ++f) {
        const float t = float(f) / 60.0f;
        SamplingContext fresh(c);
        EXPECT_EQ(largest_difference(sample(nullptr, &c, rig.skeleton, t, playing), sample(nullptr, &c, rig.skeleton, t, fresh)), 0.0f) << t;
    }
}

TEST(RuntimeClip, DecodedKeysFollowEveryMoveOfTheTime) {
    // The context keeps each lanes group's two keys decoded. Whatever the time does (stays,
    // steps within a key, moves one key on, goes back, jumps, wraps, reset), the pose must be
    // the one a fresh context gives, to the bit.
    const Rig rig = make_rig();
    const CompressedClip c = compress_clip(rig.clip, rig.skeleton);
    ASSERT_TRUE(std::any_of(c.groups().begin(), c.groups().end(),
                            [](std::uint32_t g) { return g != CompressedClip::general_group; }));
    const float key = 1.0f / 30.0f;
    std::vector<float> times;
    for (int f = 0; f < 150; ++f) times.push_back(float(f) / 60.0f);  // forward, past the loop
    for (float t : {0.5f, 0.5f, 0.51f, 0.5f + key, 0.5f + 2 * key, 0.5f + key, 0.49f, 0.2f, 1.9f, 1.99f, 2.01f, 0.0f,
                    1.0f, 1.0f + key, 1.0f + 3 * key, -0.3f})
        times.push_back(t);
    SamplingContext playing(c);
    for (std::size_t i = 0; i < times.size(); ++i) {
        if (i == times.size() - 3) playing.reset();
        SamplingContext fresh(c);
        EXPECT_EQ(largest_difference(sample(nullptr, &c, rig.skeleton, times[i], playing),
                                     sample(nullptr, &c, rig.skeleton, times[i], fresh)),
                  0.0f)
            << i << " at " << times[i];
    }
}

TEST(RuntimeClip, SamplesBetweenKeysInterpolateTheKeysItDecoded) {
    // Between two keys the sampler gives the lerp of the two keys it decodes there (what it
    // gives at their times), to the bit, and their shortest slerp: on the lanes path with
    // every track segmented (joints 8-11 of the rig, read without track headers) as on the
    // general one (joints 0-2: joint 3's step rotation keeps their group off the lanes path).
    const Rig rig = make_rig();
    const CompressedClip c = compress_clip(rig.clip, rig.skeleton);
    ASSERT_EQ(c.full_groups().size(), 3u);
    EXPECT_EQ(c.full_groups()[0], 0);
    EXPECT_EQ(c.full_groups()[2], 1);
    for (int k : {0, 7, 31, 58}) {
        const float t0 = float(k) / 30.0f, t1 = float(k + 1) / 30.0f;  // the rig's key times
        SamplingContext ca(c), cb(c);
        const std::vector<Transform> a = sample(nullptr, &c, rig.skeleton, t0, ca);
        const std::vector<Transform> b = sample(nullptr, &c, rig.skeleton, t1, cb);
        for (float u : {0.25f, 0.5f, 0.9f}) {
            const float t = t0 + (t1 - t0) * u;
            const float s = (t - t0) / (t1 - t0);
            SamplingContext cm(c);
            const std::vector<Transform> m = sample(nullptr, &c, rig.skeleton, t, cm);
            for (std::size_t j : {0u, 1u, 2u, 8u, 9u, 10u, 11u}) {
                SCOPED_TRACE(testing::Message() << "joint " << j << " at " << t);
                EXPECT_EQ(m[j].translation, a[j].translation + (b[j].translation - a[j].translation) * s);
                EXPECT_EQ(m[j].scale, a[j].scale + (b[j].scale - a[j].scale) * s);
                glm::quat r = slerp_shortest(a[j].rotation, b[j].rotation, s);
                if (glm::dot(m[j].rotation, r) < 0.0f) r = -r;
                for (int i = 0; i < 4; ++i) EXPECT_NEAR(m[j].rotation[i], r[i], 1e-6f);
            }
        }
    }
}

TEST(RuntimeClip, EveryLevelSamplesTheSameBits) {
    // The wider levels decode keys with vector shifts but the same one product and one sum
    // per value, so every level the CPU has samples what the baseline (and the builder's
    // error measurement) does, to the bit: forward play past the loop with one context, and
    // jumps with fresh ones, on the rig (lanes groups full and general) and the demo clips.
    // The clips are built at the baseline (the builder measures through the sampler), so a
    // wrong wider path cannot change what they hold.
    const Rig rig = make_rig();
    const Model demo = demo::make_character();
    std::vector<std::pair<const Skeleton*, CompressedClip>> clips;
    force_isa(Isa::baseline);
    clips.emplace_back(&rig.skeleton, compress_clip(rig.clip, rig.skeleton));
    for (const Clip& clip : demo.clips) clips.emplace_back(&demo.skeleton, compress_clip(clip, demo.skeleton));
    force_isa(Isa::automatic);
    ASSERT_EQ(clips[0].second.full_groups()[2], 1);
    for (const auto& [skeleton, c] : clips)
        ASSERT_TRUE(std::any_of(c.groups().begin(), c.groups().end(),
                                [](std::uint32_t g) { return g != CompressedClip::general_group; }))
            << c.name();
    std::vector<Isa> levels{Isa::baseline};
    for (Isa isa : {Isa::avx2, Isa::avx512})
        if (isa_available(isa)) levels.push_back(isa);
    for (const auto& [skeleton, c] : clips) {
        std::vector<std::vector<Transform>> expected;
        for (Isa isa : levels) {
            force_isa(isa);
            SamplingContext playing(c);
            for (int f = 0; f < 150; ++f) {
                const float t = float(f) * c.duration() / 97.0f + (f % 11 == 0 ? 0.37f * c.duration() : 0.0f);
                SamplingContext fresh(c);
                const std::vector<Transform> a = sample(nullptr, &c, *skeleton, t, playing);
                const std::vector<Transform> b = sample(nullptr, &c, *skeleton, t, fresh);
                if (isa == Isa::baseline) {
                    expected.push_back(a);
                    expected.push_back(b);
                    continue;
                }
                SCOPED_TRACE(testing::Message() << c.name() << " at " << t << ", " << isa_name(isa));
                EXPECT_EQ(largest_difference(a, expected[std::size_t(2 * f)]), 0.0f);
                EXPECT_EQ(largest_difference(b, expected[std::size_t(2 * f + 1)]), 0.0f);
            }
        }
        force_isa(Isa::automatic);
    }
}

TEST(RuntimeClip, JointToleranceTightensThatJoint) {
    const Rig rig = make_rig();
    const CompressedClip plain = compress_clip(rig.clip, rig.skeleton);
    CompressionSettings tight;
    tight.joint_tolerances = {{"j6", 5.6e-7f}};
    const CompressedClip c = compress_clip(rig.clip, rig.skeleton, tight);
    const ClipError e = measure_clip_error(rig.clip, c, rig.skeleton);
    const float height = bind_pose_height(rig.skeleton);
    EXPECT_LE(e.joint_max[6], 5.6e-7f * height);
    EXPECT_GT(measure_clip_error(rig.clip, plain, rig.skeleton).joint_max[6], 5.6e-7f * height);
    EXPECT_GT(c.bytes(), plain.bytes());
    for (std::size_t j = 0; j < rig.skeleton.size(); ++j) EXPECT_LE(e.joint_max[j], c.tolerance()) << j;
}

TEST(RuntimeClip, AnimatorSamplesRuntimeClips) {
    const Model demo = demo::make_character();
    std::vector<CompressedClip> runtime;
    for (const Clip& c : demo.clips) runtime.push_back(compress_clip(c, demo.skeleton, lossless_settings()));
    Animator floats(demo), compressed(demo, {}, runtime);
    AnimatorInput input;
    input.base = {0, 0.37f, Wrap::loop};
    floats.update(input);
    compressed.update(input);
    for (std::size_t j = 0; j < demo.skeleton.size(); ++j)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) EXPECT_NEAR(floats.models()[j][c][r], compressed.models()[j][c][r], 1e-6f);
    EXPECT_THROW(Animator(demo, {}, std::span(runtime).first(1)), Error);
}

TEST(RuntimeClip, HalfTurnStaysQuantized) {
    // 4 joints (one group of the sampler's lanes) each turning a full turn about y: near the
    // half turn w is near 0, where rebuilding it from x, y, z loses precision; those segments
    // rebuild y instead, and the tracks stay quantized within the tolerance.
    const int n = 4;
    const Skeleton skeleton = chain(n, 0.5f);
    Clip clip("turn", 2.0f, std::size_t(n));
    std::vector<float> times;
    for (int k = 0; k <= 120; ++k) times.push_back(float(k) / 60.0f);
    for (int j = 0; j < n; ++j) {
        std::vector<glm::quat> r;
        for (float t : times)
            r.push_back(glm::angleAxis(3.14159265f * (t + 0.3f * float(j)), glm::normalize(glm::vec3(0.1f * float(j), 1.0f, 0.0f))));
        clip.set_rotation(std::size_t(j), times, r);
    }
    const CompressedClip c = compress_clip(clip, skeleton);
    EXPECT_LE(measure_clip_error(clip, c, skeleton).max, c.tolerance());
    int rebuilt_other = 0;
    for (int j = 0; j < n; ++j) {
        const CompressedTrack& t = c.tracks()[std::size_t(3 * j + 1)];
        ASSERT_EQ(t.format, CompressedTrack::segmented) << j;
        for (std::uint32_t s = 0; s < (t.frames + CompressedClip::segment_keys - 1) / CompressedClip::segment_keys; ++s)
            rebuilt_other += c.segments()[8 * (t.data + s) + 3] >> 5 != 0;
    }
    EXPECT_GT(rebuilt_other, 0);
}

TEST(RuntimeClip, BadInputIsOneError) {
    const Rig rig = make_rig();
    auto message = [&](const CompressionSettings& s) -> std::string {
        try {
            compress_clip(rig.clip, rig.skeleton, s);
        } catch (const Error& e) {
            return e.what();
        }
        return "no error";
    };
    for (const float bad : {0.0f, -1e-4f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        CompressionSettings s;
        s.tolerance = bad;
        EXPECT_EQ(message(s).rfind("compress_clip: clip 'rig': tolerance ", 0), 0u) << message(s);
        EXPECT_NE(message(s).find("is not a finite number > 0"), std::string::npos);
        s = {};
        s.vertex_distance = bad;
        EXPECT_EQ(message(s).rfind("compress_clip: clip 'rig': vertex distance ", 0), 0u) << message(s);
        s = {};
        s.joint_tolerances = {{"j2", bad}};
        EXPECT_EQ(message(s).rfind("compress_clip: clip 'rig': tolerance of joint 'j2' ", 0), 0u) << message(s);
    }
    CompressionSettings s;
    s.joint_tolerances = {{"hand", 1e-5f}};
    EXPECT_EQ(message(s), "compress_clip: clip 'rig': joint tolerance for 'hand': the skeleton has no such joint");
    // A skeleton of another size, and a rest pose that is not finite.
    EXPECT_THROW(compress_clip(rig.clip, demo::make_character().skeleton), Error);
    std::vector<Transform> rest(rig.skeleton.rest().begin(), rig.skeleton.rest().end());
    rest[4].translation.y = std::numeric_limits<float>::quiet_NaN();
    const Skeleton broken(std::vector<std::string>(rig.skeleton.names().begin(), rig.skeleton.names().end()),
                          std::vector<std::int32_t>(rig.skeleton.parents().begin(), rig.skeleton.parents().end()), rest);
    try {
        compress_clip(rig.clip, broken);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "skeleton: joint 4 'j4' has a rest pose that is not finite");
    }
    // A NaN key cannot reach the builder through Clip, which refuses it when set.
    Clip clip("nan", 1.0f, 12);
    const float times[] = {0.0f, 1.0f};
    const glm::vec3 values[] = {glm::vec3(0.0f), glm::vec3(std::numeric_limits<float>::quiet_NaN())};
    EXPECT_THROW(clip.set_translation(2, times, values), Error);
    // SamplingJob takes exactly one of the two clips, with a context bound to it.
    const CompressedClip c = compress_clip(rig.clip, rig.skeleton);
    SamplingContext bound(c), other(rig.clip);
    std::vector<Transform> out(rig.skeleton.size());
    EXPECT_TRUE((SamplingJob{nullptr, 0.0f, Wrap::loop, &bound, rig.skeleton.rest(), out, &c}.validate()));
    EXPECT_FALSE((SamplingJob{&rig.clip, 0.0f, Wrap::loop, &bound, rig.skeleton.rest(), out, &c}.validate()));
    EXPECT_FALSE((SamplingJob{nullptr, 0.0f, Wrap::loop, &other, rig.skeleton.rest(), out, &c}.validate()));
    EXPECT_FALSE((SamplingJob{nullptr, 0.0f, Wrap::loop, &bound, rig.skeleton.rest(), std::span(out).first(3), &c}.validate()));
}
