#include <sinew/animation/compressed_clip.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>

#include "quantize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>

namespace sinew::animation {

std::size_t CompressedClip::bytes() const {
    return tracks_.size() * sizeof(CompressedTrack) + times_.size() * sizeof(float) + values_.size() * sizeof(float) +
           packed_.size() + keep_words_.size() * sizeof(std::uint64_t) + keep_ranks_.size() * sizeof(std::uint32_t) +
           segments_.size() + segment_offsets_.size() * sizeof(std::uint32_t) +
           groups_.size() * sizeof(std::uint32_t) + full_groups_.size();
}

std::size_t CompressedClip::stored_keys() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
        const CompressedTrack& t = tracks_[i];
        if (t.format == CompressedTrack::constant) {
            n += 1;
        } else if (t.format == CompressedTrack::raw || t.format == CompressedTrack::segmented) {
            n += t.frames;
        } else if (t.format == CompressedTrack::quantized) {
            for (std::uint32_t w = 0; w < (t.frames + 63) / 64; ++w)
                n += std::size_t(__builtin_popcountll(keep_words_[t.index + w]));
        }
    }
    return n;
}

namespace {

float mean_scale(const glm::mat4& m) {
    return (glm::length(glm::vec3(m[0])) + glm::length(glm::vec3(m[1])) + glm::length(glm::vec3(m[2]))) / 3.0f;
}

std::vector<glm::mat4> rest_models(const Skeleton& skeleton) {
    std::vector<glm::mat4> models(skeleton.size(), glm::mat4(1.0f));
    LocalToModelJob{&skeleton, skeleton.rest(), models}.run();
    return models;
}

}  // namespace

float bind_pose_height(const Skeleton& skeleton) {
    const std::vector<glm::mat4> models = rest_models(skeleton);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (std::size_t j = 0; j < models.size(); ++j) {
        const glm::vec3 p(models[j][3]);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(mean_scale(models[j])))
            throw Error("skeleton: joint " + std::to_string(j) + " '" + skeleton.name(j) +
                        "' has a rest pose that is not finite");
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    if (models.empty()) return 1.0f;
    const glm::vec3 extent = hi - lo;
    const float height = std::max({extent.x, extent.y, extent.z});
    return height > 0.0f ? height : 1.0f;
}

namespace {

// ---- error of one track's values, in model units ----

// The angle between two unit quaternions as rotations, from the chord (acos of the dot loses
// all precision for the small angles that matter here).
double rotation_angle(const float* a, const float* b) {
    double dot = 0, plus = 0, minus = 0;
    for (int c = 0; c < 4; ++c) {
        dot += double(a[c]) * b[c];
        plus += (double(a[c]) + b[c]) * (double(a[c]) + b[c]);
        minus += (double(a[c]) - b[c]) * (double(a[c]) - b[c]);
    }
    const double chord = std::sqrt(dot >= 0 ? minus : plus);
    return 4.0 * std::asin(std::min(1.0, chord / 2.0));
}

struct JointInfo {
    float tolerance = 0;       // absolute, for this joint's vertices
    float local_distance = 0;  // the virtual vertices' distance in the joint's own units
    float parent_scale = 1;    // the parent's bind-pose model scale (model units per parent unit)
    float radius = 0;          // farthest virtual vertex at or below the joint, in its units
    float max_scale = 1;       // largest |scale| component the clip gives it
};

// Model-space displacement bound for a difference between values a and b of a channel.
double channel_error(int channel, const JointInfo& j, const float* a, const float* b) {
    if (channel == 1) return rotation_angle(a, b) * j.max_scale * j.radius * j.parent_scale;
    double d = 0;
    if (channel == 0) {
        for (int c = 0; c < 3; ++c) d += (double(a[c]) - b[c]) * (double(a[c]) - b[c]);
        return std::sqrt(d) * j.parent_scale;
    }
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(double(a[c]) - b[c]));
    return d * j.radius * j.parent_scale;
}

// ---- one track's encoding ----

struct Encoded {
    CompressedTrack::Format format = CompressedTrack::rest;
    std::uint8_t bits = 0;
    Interpolation interpolation = Interpolation::linear;
    std::vector<float> values;        // constant: C; quantized: min[3], step[3]; segmented: min[3], extent[3]; raw: all
    std::vector<std::uint32_t> q;     // quantized, segmented: 3 per stored key
    std::vector<std::uint8_t> keep;   // quantized: 1 per frame that is stored
    std::vector<std::uint8_t> segments;  // segmented: 8 per segment (detail::bits_mask's record)
};

constexpr std::uint32_t segment_keys = CompressedClip::segment_keys;
static_assert(segment_keys % 8 == 0, "a full segment is a whole number of bytes at any bit count");

std::size_t segment_count(std::size_t frames) { return std::max<std::size_t>(1, (frames + segment_keys - 1) / segment_keys); }

struct TrackSource {
    int channel = 0;     // 0 T, 1 R, 2 S
    int C = 3;           // components
    std::span<const float> times;
    std::vector<float> values;  // frames x C (for cubic: 3 x frames x C)
    Interpolation interpolation = Interpolation::linear;
    std::size_t frames() const { return times.size(); }
    const float* value(std::size_t k) const { return values.data() + k * std::size_t(C); }
};

void interpolate(const TrackSource& src, const float* a, const float* b, float s, float* out) {
    if (src.C == 4) {
        const glm::quat qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
        const glm::quat r = s == 1.0f ? qb : slerp_shortest(qa, qb, s);
        out[0] = r.x, out[1] = r.y, out[2] = r.z, out[3] = r.w;
        return;
    }
    for (int c = 0; c < 3; ++c) out[c] = a[c] + (b[c] - a[c]) * s;
}

float fraction(std::span<const float> ts, std::size_t a, std::size_t b, std::size_t f) {
    const float dt = ts[b] - ts[a];
    return dt > 0.0f ? std::clamp((ts[f] - ts[a]) / dt, 0.0f, 1.0f) : 1.0f;
}

// Largest error over every frame of the track rebuilt from `stored` (C floats per kept frame)
// the way the sampler does (interpolating between kept frames).
double rebuilt_error(const TrackSource& src, const JointInfo& j, const std::vector<std::uint32_t>& kept,
                     const std::vector<float>& stored) {
    const int C = src.C;
    double worst = 0;
    if (kept.size() == 1) {
        for (std::size_t f = 0; f < src.frames(); ++f) worst = std::max(worst, channel_error(src.channel, j, src.value(f), &stored[0]));
        return worst;
    }
    float v[4];
    for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
        const std::size_t a = kept[i], b = kept[i + 1];
        const bool last = i + 2 == kept.size();
        for (std::size_t f = a; f < b || (last && f == b); ++f) {
            if (src.interpolation == Interpolation::step)
                std::copy_n(&stored[(f == b ? i + 1 : i) * std::size_t(C)], C, v);
            else
                interpolate(src, &stored[i * std::size_t(C)], &stored[(i + 1) * std::size_t(C)], fraction(src.times, a, b, f), v);
            worst = std::max(worst, channel_error(src.channel, j, src.value(f), v));
        }
    }
    return worst;
}

// Greedy key reduction on the float values: from each kept key, the farthest next key (up to
// 256 frames on) such that interpolating between the two reproduces every frame in between
// within `budget`.
std::vector<std::uint32_t> reduce(const TrackSource& src, const JointInfo& j, double budget) {
    const std::size_t n = src.frames();
    std::vector<std::uint32_t> kept{0};
    float v[4];
    std::size_t a = 0;
    while (a + 1 < n) {
        std::size_t best = a + 1;
        for (std::size_t b = a + 2; b < n && b <= a + 256; ++b) {
            bool ok = true;
            for (std::size_t f = a + 1; f < b && ok; ++f) {
                interpolate(src, src.value(a), src.value(b), fraction(src.times, a, b, f), v);
                ok = channel_error(src.channel, j, src.value(f), v) <= budget;
            }
            if (!ok) break;
            best = b;
        }
        kept.push_back(std::uint32_t(best));
        a = best;
    }
    return kept;
}

Encoded raw(const TrackSource& src) {
    Encoded e;
    e.format = src.frames() == 1 ? CompressedTrack::constant : CompressedTrack::raw;
    e.interpolation = src.interpolation;
    e.values = src.frames() == 1 ? std::vector<float>(src.values.begin() + (src.interpolation == Interpolation::cubic ? src.C : 0),
                                                      src.values.begin() + (src.interpolation == Interpolation::cubic ? 2 : 1) * src.C)
                                 : src.values;
    return e;
}

std::size_t encoded_bytes(const Encoded& e) {
    std::size_t data = (e.q.size() * e.bits + 7) / 8;
    if (e.format == CompressedTrack::segmented) {
        data = 0;
        const std::size_t count = e.segments.size() / 8;
        for (std::size_t s = 0; s < count; ++s)
            data += (std::min<std::size_t>(segment_keys, e.q.size() / 3 - s * segment_keys) * 3 * (e.segments[8 * s + 3] & detail::bits_mask) + 7) / 8;
        data += count * 8 + (count + 7) / 8 * 4;
    }
    return e.values.size() * sizeof(float) + data + (e.keep.size() + 63) / 64 * 12;
}

// The rebuilt component of a rotation track's keys k0..k1 (detail::place_rebuilt's code): w
// unless some key's |w| is under 0.25 (within 29 degrees of a half turn), then the component
// whose smallest magnitude is largest.
int rebuilt_code(const TrackSource& src, std::size_t k0, std::size_t k1) {
    if (src.C != 4) return 0;
    float smallest[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    for (std::size_t k = k0; k < k1; ++k)
        for (int c = 0; c < 4; ++c) smallest[c] = std::min(smallest[c], std::abs(src.value(k)[c]));
    if (smallest[3] >= 0.25f) return 0;
    const int d = int(std::max_element(smallest, smallest + 4) - smallest);
    return d == 3 ? 0 : d + 1;
}

// The three stored components of key k with `code`'s component rebuilt (kept >= 0).
std::array<float, 3> stored_three(const TrackSource& src, std::size_t k, int code) {
    const float* v = src.value(k);
    if (src.C != 4) return {v[0], v[1], v[2]};
    const int d = detail::rebuilt_component(code);
    const float sign = v[d] < 0.0f ? -1.0f : 1.0f;
    std::array<float, 3> out{};
    for (int c = 0, o = 0; c < 4; ++c)
        if (c != d) out[std::size_t(o++)] = sign * v[c];
    return out;
}

// Every key, in segments: per segment the fewest bits (0..19) whose decoded keys stay within
// the segment's budget, against the segment's own range (8-bit fractions of the track's).
// Empty values when a segment needs more than 19 bits.
Encoded encode_segmented(const TrackSource& src, const JointInfo& j, std::span<const double> budgets) {
    const std::size_t n = src.frames();
    const int C = src.C;
    std::vector<int> codes(segment_count(n));
    std::vector<std::array<float, 3>> xyz(n);
    for (std::size_t s = 0; s < codes.size(); ++s) {
        const std::size_t k0 = s * segment_keys, k1 = std::min<std::size_t>(n, k0 + segment_keys);
        codes[s] = rebuilt_code(src, k0, k1);
        for (std::size_t k = k0; k < k1; ++k) xyz[k] = stored_three(src, k, codes[s]);
    }
    float lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
        lo[c] = hi[c] = xyz[0][c];
        for (const auto& p : xyz) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    }
    Encoded e;
    e.format = CompressedTrack::segmented;
    e.interpolation = src.interpolation;
    const float extent[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    e.values = {lo[0], lo[1], lo[2], extent[0] / 255.0f, extent[1] / 255.0f, extent[2] / 255.0f};
    const float* unit = &e.values[3];
    std::uint32_t prefix = 0;  // bits of the segments before this one in its group of 8
    e.q.resize(3 * n);
    for (std::size_t s = 0; s < segment_count(n); ++s) {
        const std::size_t k0 = s * segment_keys, k1 = std::min<std::size_t>(n, k0 + segment_keys);
        // The segment's range in 255ths of the track's, rounded outwards.
        double ulo[3], uhi[3];
        for (int c = 0; c < 3; ++c) {
            ulo[c] = 1.0, uhi[c] = 0.0;
            for (std::size_t k = k0; k < k1; ++k) {
                const double u = extent[c] > 0.0f ? (double(xyz[k][c]) - lo[c]) / extent[c] : 0.0;
                ulo[c] = std::min(ulo[c], u), uhi[c] = std::max(uhi[c], u);
            }
        }
        bool found = false;
        for (std::uint32_t bits = 0; bits <= 19 && !found; ++bits) {
            std::uint8_t range[6];
            for (int c = 0; c < 3; ++c) {
                if (bits == 0) {  // one value: the middle of the segment's range
                    range[c] = std::uint8_t(std::clamp(std::lround(127.5 * (ulo[c] + uhi[c])), 0l, 255l));
                    range[3 + c] = 0;
                } else {
                    const long a = std::clamp(long(std::floor(ulo[c] * 255.0)), 0l, 255l);
                    const long b = std::clamp(long(std::ceil(uhi[c] * 255.0)), a, 255l);
                    range[c] = std::uint8_t(a), range[3 + c] = std::uint8_t(b - a);
                }
            }
            float base[3], step[3];
            for (int c = 0; c < 3; ++c) detail::segment_range(lo[c], unit[c], range[c], range[3 + c], bits, base[c], step[c]);
            const std::uint32_t top = bits ? (1u << bits) - 1u : 0u;
            bool ok = true;
            for (std::size_t k = k0; k < k1 && ok; ++k) {
                float d[4];
                for (int c = 0; c < 3; ++c) {
                    const std::uint32_t q = step[c] > 0.0f ? std::uint32_t(std::clamp(std::lround((xyz[k][c] - base[c]) / step[c]), 0l, long(top))) : 0u;
                    e.q[3 * k + std::size_t(c)] = q;
                    d[c] = detail::dequantize(base[c], q, step[c]);
                }
                if (C == 4) detail::rotation_from_xyz(d), detail::place_rebuilt(d, codes[s]);
                ok = channel_error(src.channel, j, src.value(k), d) <= budgets[s];
            }
            if (!ok) continue;
            found = true;
            if (s % 8 == 0) prefix = 0;
            const std::uint8_t record[8] = {range[0], range[1], range[2], std::uint8_t(bits | std::uint32_t(codes[s]) << detail::rebuilt_shift),
                                            range[3], range[4], range[5], std::uint8_t(prefix)};
            e.segments.insert(e.segments.end(), record, record + 8);
            prefix += bits;  // at most 7 x 19 before the last of a group
        }
        if (!found) return {};
    }
    return e;
}

Encoded encode(const TrackSource& src, const JointInfo& j, double budget, bool reduce_keys);

// The smallest encoding within the budgets (one per segment; the whole-track forms take the
// smallest): constant, segmented, and with key reduction the reduced track (on a dense noisy
// capture, halving the quantization's budget costs more bits than the dropped keys save).
Encoded encode_smallest(const TrackSource& src, const JointInfo& j, std::span<const double> budgets, bool reduce_keys) {
    const double budget = *std::min_element(budgets.begin(), budgets.end());
    Encoded whole = encode(src, j, budget, false);
    if (whole.format != CompressedTrack::segmented) return whole;
    Encoded all = encode_segmented(src, j, budgets);
    if (all.values.empty()) return raw(src);
    if (!reduce_keys || src.interpolation != Interpolation::linear || src.frames() <= 2) return all;
    Encoded reduced = encode(src, j, budget, true);
    return reduced.format == CompressedTrack::quantized && encoded_bytes(reduced) < encoded_bytes(all) ? reduced : all;
}

// Rest, floats, a constant, or (reduce_keys) a reduced track quantized at one range; else an
// empty segmented track: the caller encodes it.
Encoded encode(const TrackSource& src, const JointInfo& j, double budget, bool reduce_keys) {
    const std::size_t n = src.frames();
    if (n == 0) return {};
    if (src.interpolation == Interpolation::cubic || n == 1) return raw(src);
    const int C = src.C;
    // Constant within the budget: one value.
    double spread = 0;
    for (std::size_t k = 1; k < n; ++k) spread = std::max(spread, channel_error(src.channel, j, src.value(0), src.value(k)));
    if (spread <= budget) {
        Encoded e;
        e.format = CompressedTrack::constant;
        e.values.assign(src.value(0), src.value(0) + C);
        return e;
    }
    if (!reduce_keys) {
        Encoded e;
        e.format = CompressedTrack::segmented;
        return e;
    }
    const std::vector<std::uint32_t> kept = reduce(src, j, 0.5 * budget);
    std::vector<float> floats;
    for (std::uint32_t k : kept) floats.insert(floats.end(), src.value(k), src.value(k) + C);
    const double quantize_budget = budget - rebuilt_error(src, j, kept, floats);
    std::vector<std::array<float, 3>> xyz(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) xyz[i] = stored_three(src, kept[i], 0);
    float lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
        lo[c] = hi[c] = xyz[0][c];
        for (const auto& p : xyz) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    }
    auto quantize = [&](int bits, Encoded& e, std::vector<float>& decoded) {
        const std::uint32_t top = (1u << bits) - 1u;
        float step[3];
        for (int c = 0; c < 3; ++c) step[c] = hi[c] > lo[c] ? (hi[c] - lo[c]) / float(top) : 0.0f;
        e.format = CompressedTrack::quantized;
        e.bits = std::uint8_t(bits);
        e.interpolation = src.interpolation;
        e.values = {lo[0], lo[1], lo[2], step[0], step[1], step[2]};
        e.q.clear();
        decoded.clear();
        for (const auto& p : xyz) {
            float d[4];
            for (int c = 0; c < 3; ++c) {
                const std::uint32_t q =
                    step[c] > 0.0f ? std::uint32_t(std::clamp(std::lround((p[c] - lo[c]) / step[c]), 0l, long(top))) : 0u;
                e.q.push_back(q);
                d[c] = detail::dequantize(lo[c], q, step[c]);
            }
            if (C == 4) detail::rotation_from_xyz(d);
            decoded.insert(decoded.end(), d, d + C);
        }
    };
    // The fewest bits whose rebuilt track stays within the budget (the error falls with the
    // bits, so a binary search finds it).
    Encoded best;
    std::vector<float> decoded;
    int lo_bits = 1, hi_bits = 19, found = 0;  // 3 x 19 bits and a 7-bit shift: one 64-bit read
    while (lo_bits <= hi_bits) {
        const int mid = (lo_bits + hi_bits) / 2;
        Encoded e;
        quantize(mid, e, decoded);
        if (rebuilt_error(src, j, kept, decoded) <= quantize_budget) {
            found = mid;
            best = std::move(e);
            hi_bits = mid - 1;
        } else {
            lo_bits = mid + 1;
        }
    }
    if (!found) return raw(src);
    best.keep.assign(n, 0);
    for (std::uint32_t k : kept) best.keep[k] = 1;
    return best;
}

// The source's sample times: every key time of every track, and the midpoints between
// consecutive ones, inside [0, duration].
std::vector<float> sample_times(const Clip& clip) {
    std::vector<float> t{0.0f, clip.duration()};
    for (const TrackHeader& h : clip.tracks())
        for (std::uint32_t k = 0; k < h.key_count; ++k) t.push_back(std::clamp(clip.times()[h.first_time + k], 0.0f, clip.duration()));
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    const std::size_t keys = t.size();
    for (std::size_t i = 0; i + 1 < keys; ++i) t.push_back(0.5f * (t[i] + t[i + 1]));
    std::sort(t.begin(), t.end());
    return t;
}

std::vector<float> local_distances(const Skeleton& skeleton, float distance) {
    const std::vector<glm::mat4> models = rest_models(skeleton);
    std::vector<float> d(skeleton.size());
    for (std::size_t j = 0; j < d.size(); ++j) {
        const float s = mean_scale(models[j]);
        d[j] = s > 0.0f ? distance / s : distance;
    }
    return d;
}

}  // namespace

namespace {

// The error of every joint's vertices at every sample time: visit(time, joint, error).
template <class Visit>
void visit_errors(const Clip& source, const CompressedClip& compressed, const Skeleton& skeleton, Visit&& visit) {
    const std::size_t n = skeleton.size();
    if (source.joint_count() != n || compressed.joint_count() != n)
        throw Error("measure_clip_error: clip '" + source.name() + "' has " + std::to_string(source.joint_count()) +
                    " joints, its runtime clip " + std::to_string(compressed.joint_count()) + ", the skeleton " +
                    std::to_string(n));
    const std::vector<float> distance = local_distances(skeleton, compressed.vertex_distance());
    SamplingContext a(source), b(compressed);
    Pose pa(skeleton), pb(skeleton);
    std::vector<glm::mat4> ma(n), mb(n);
    for (float t : sample_times(source)) {
        SamplingJob{&source, t, Wrap::clamp, &a, skeleton.rest(), pa.joints}.run();
        SamplingJob{nullptr, t, Wrap::clamp, &b, skeleton.rest(), pb.joints, &compressed}.run();
        LocalToModelJob{&skeleton, pa.joints, ma}.run();
        LocalToModelJob{&skeleton, pb.joints, mb}.run();
        for (std::size_t j = 0; j < n; ++j) {
            const glm::vec3 dorigin = glm::vec3(ma[j][3]) - glm::vec3(mb[j][3]);
            float e = glm::length(dorigin);
            for (int axis = 0; axis < 3; ++axis) {
                const glm::vec3 d = (glm::vec3(ma[j][axis]) - glm::vec3(mb[j][axis])) * distance[j];
                // Not std::max: it would pass over a NaN (a joint's own axes can be NaN while
                // its origin, set by the joints above, is not).
                for (const float v : {glm::length(dorigin + d), glm::length(dorigin - d)})
                    if (!(v <= e)) e = v;
            }
            if (!std::isfinite(e)) e = INFINITY;
            visit(t, j, e);
        }
    }
}

}  // namespace

ClipError measure_clip_error(const Clip& source, const CompressedClip& compressed, const Skeleton& skeleton) {
    ClipError result;
    result.joint_max.assign(skeleton.size(), 0.0f);
    std::vector<float> per_time;
    float last = NAN;
    visit_errors(source, compressed, skeleton, [&](float t, std::size_t j, float e) {
        if (!(t == last)) per_time.push_back(0.0f), last = t;
        result.joint_max[j] = std::max(result.joint_max[j], e);
        if (e > result.max) result.max = e, result.worst_time = t, result.worst_joint = std::int32_t(j);
        per_time.back() = std::max(per_time.back(), e);
    });
    result.samples = per_time.size();
    if (per_time.empty()) return result;  // no joints: nothing to be off
    std::sort(per_time.begin(), per_time.end());
    result.p99 = per_time[std::min(per_time.size() - 1, std::size_t(std::ceil(0.99 * double(per_time.size()))) - 1)];
    return result;
}

class ClipCompressor {
public:
    static CompressedClip build(const Clip& clip, const Skeleton& skeleton, const CompressionSettings& settings);

private:
    static CompressedClip assemble(const Clip& clip, const std::vector<Encoded>& tracks);
};

CompressedClip ClipCompressor::assemble(const Clip& source, const std::vector<Encoded>& tracks) {
    CompressedClip clip;
    clip.name_ = source.name();
    clip.duration_ = source.duration();
    clip.tracks_.resize(tracks.size());
    // Only the time arrays a stored track reads, each once: arrays of equal times are one
    // (an importer may give each joint its own copy), which also lets the sampler find the
    // key once for all of them.
    std::map<std::vector<float>, std::uint32_t> time_arrays;
    std::vector<std::uint64_t> bits;
    std::uint64_t bit_count = 0;
    auto put = [&](std::uint32_t value, int width) {
        for (int b = 0; b < width; ++b, ++bit_count) {
            if (bit_count % 64 == 0) bits.push_back(0);
            if ((value >> b) & 1u) bits.back() |= std::uint64_t(1) << (bit_count % 64);
        }
    };
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        const Encoded& e = tracks[i];
        const TrackHeader& h = source.tracks()[i];
        CompressedTrack& t = clip.tracks_[i];
        t.format = e.format;
        t.interpolation = e.interpolation;
        if (e.format == CompressedTrack::rest) continue;
        t.values = std::uint32_t(clip.values_.size());
        clip.values_.insert(clip.values_.end(), e.values.begin(), e.values.end());
        if (e.format == CompressedTrack::constant) continue;
        std::vector<float> key(source.times().begin() + h.first_time, source.times().begin() + h.first_time + h.key_count);
        auto it = time_arrays.find(key);
        if (it == time_arrays.end()) {
            it = time_arrays.emplace(key, std::uint32_t(clip.times_.size())).first;
            clip.times_.insert(clip.times_.end(), key.begin(), key.begin() + h.key_count);
        }
        t.first_time = it->second;
        t.frames = h.key_count;
        if (e.format == CompressedTrack::segmented) {
            // Byte-aligned; a full segment is a whole number of bytes, so the segments of a
            // track follow from the first's byte and their bit counts.
            while (bit_count % 8) put(0, 1);
            t.data = std::uint32_t(clip.segments_.size() / 8);
            t.index = std::uint32_t(clip.segment_offsets_.size());
            for (std::size_t s = 0; s < e.segments.size() / 8; ++s) {
                if (s % 8 == 0) clip.segment_offsets_.push_back(std::uint32_t(bit_count / 8));
                const std::size_t k0 = s * segment_keys, k1 = std::min<std::size_t>(h.key_count, k0 + segment_keys);
                for (std::size_t k = 3 * k0; k < 3 * k1; ++k) put(e.q[k], int(e.segments[8 * s + 3] & detail::bits_mask));
            }
            clip.segments_.insert(clip.segments_.end(), e.segments.begin(), e.segments.end());
            continue;
        }
        if (e.format != CompressedTrack::quantized) continue;
        t.bits = e.bits;
        t.data = std::uint32_t(bit_count);
        for (std::uint32_t q : e.q) put(q, e.bits);
        t.index = std::uint32_t(clip.keep_words_.size());
        std::uint32_t count = 0;
        for (std::size_t w = 0; w < (e.keep.size() + 63) / 64; ++w) {
            std::uint64_t word = 0;
            for (std::size_t b = 0; b < 64 && w * 64 + b < e.keep.size(); ++b)
                if (e.keep[w * 64 + b]) word |= std::uint64_t(1) << b;
            clip.keep_words_.push_back(word);
            clip.keep_ranks_.push_back(count);
            count += std::uint32_t(__builtin_popcountll(word));
        }
    }
    // Track headers and segment offsets address packed() in 32 bits (bits for a key-reduced
    // track's first key, bytes for a segment group's): past that the offsets would wrap.
    if (bit_count > std::uint64_t(UINT32_MAX))
        throw Error("compress_clip: clip '" + source.name() + "' needs " + std::to_string((bit_count + 7) / 8) +
                    " bytes of quantized keys, more than a runtime clip addresses (512 MiB): split the clip");
    clip.values_.resize(clip.values_.size() + 4, 0.0f);  // the sampler loads 4 floats at a range's step or unit
    // Which groups of 4 joints take the sampler's lanes path, found once here.
    for (std::size_t g = 0; g + 12 <= clip.tracks_.size(); g += 12) {
        std::uint32_t timed = std::uint32_t(clip.tracks_.size());
        for (std::size_t i = g; i < g + 12 && timed != CompressedClip::general_group; ++i) {
            const CompressedTrack& t = clip.tracks_[i];
            if (t.format == CompressedTrack::rest || t.format == CompressedTrack::constant) continue;
            if (t.format != CompressedTrack::segmented || t.interpolation != Interpolation::linear)
                timed = CompressedClip::general_group;
            else if (timed == clip.tracks_.size())
                timed = std::uint32_t(i);
            else if (t.first_time != clip.tracks_[timed].first_time || t.frames != clip.tracks_[timed].frames)
                timed = CompressedClip::general_group;
        }
        clip.groups_.push_back(timed);
        bool full = timed != CompressedClip::general_group;
        for (std::size_t i = g; i < g + 12; ++i) full = full && clip.tracks_[i].format == CompressedTrack::segmented;
        clip.full_groups_.push_back(full ? 1 : 0);
    }
    clip.packed_.resize(bits.size() * 8 + 8, 0);
    for (std::size_t w = 0; w < bits.size(); ++w)
        for (int b = 0; b < 8; ++b) clip.packed_[w * 8 + std::size_t(b)] = std::uint8_t(bits[w] >> (8 * b));
    clip.packed_.resize((bit_count + 7) / 8 + 8);  // the decoder reads 8 bytes at the last key's byte
    return clip;
}

CompressedClip ClipCompressor::build(const Clip& clip, const Skeleton& skeleton, const CompressionSettings& settings) {
    const std::string where = "compress_clip: clip '" + clip.name() + "'";
    const std::size_t n = skeleton.size();
    if (clip.joint_count() != n)
        throw Error(where + " has " + std::to_string(clip.joint_count()) + " joints, the skeleton " + std::to_string(n));
    auto positive = [&](float v, const std::string& what) {
        if (!std::isfinite(v) || !(v > 0.0f))
            throw Error(where + ": " + what + " " + std::to_string(v) + " is not a finite number > 0");
    };
    positive(settings.tolerance, "tolerance");
    positive(settings.vertex_distance, "vertex distance");
    const float height = bind_pose_height(skeleton);
    std::vector<JointInfo> joints(n);
    for (JointInfo& j : joints) j.tolerance = settings.tolerance * height;
    for (const JointTolerance& o : settings.joint_tolerances) {
        const std::int32_t j = skeleton.find(o.joint);
        if (j < 0) throw Error(where + ": joint tolerance for '" + o.joint + "': the skeleton has no such joint");
        positive(o.tolerance, "tolerance of joint '" + o.joint + "'");
        // Every joint of that name (names may repeat).
        for (std::size_t k = 0; k < n; ++k)
            if (skeleton.name(k) == o.joint) joints[k].tolerance = o.tolerance * height;
    }
    // The source's tracks as plain float arrays; a non-finite key is refused (Clip refuses
    // them when set, so this guards a clip built some other way).
    std::vector<TrackSource> sources(n * 3);
    for (std::size_t j = 0; j < n; ++j)
        for (int c = 0; c < 3; ++c) {
            TrackSource& s = sources[j * 3 + std::size_t(c)];
            s.channel = c;
            s.C = c == 1 ? 4 : 3;
            const TrackHeader& h = clip.tracks()[j * 3 + std::size_t(c)];
            s.interpolation = h.interpolation;
            s.times = clip.times().subspan(h.first_time, h.key_count);
            const std::size_t count = h.key_count * (h.interpolation == Interpolation::cubic ? 3u : 1u);
            if (!count) continue;
            const float* v = c == 0   ? &clip.translations()[h.first_value].x
                             : c == 1 ? &clip.rotations()[h.first_value].x
                                      : &clip.scales()[h.first_value].x;
            s.values.assign(v, v + count * std::size_t(s.C));
            for (std::size_t k = 0; k < s.values.size(); ++k)
                if (!std::isfinite(s.values[k]))
                    throw Error(where + ": joint " + std::to_string(j) + " '" + skeleton.name(j) + "' " +
                                (c == 0 ? "translation" : c == 1 ? "rotation" : "scale") + " key " +
                                std::to_string(k / std::size_t(s.C)) + " is not finite");
            for (float t : s.times)
                if (!std::isfinite(t)) throw Error(where + ": joint " + std::to_string(j) + " has a key time that is not finite");
        }

    CompressedClip result;
    std::vector<Encoded> encoded(n * 3);
    if (settings.lossless) {
        for (std::size_t i = 0; i < encoded.size(); ++i)
            if (sources[i].frames()) encoded[i] = raw(sources[i]);
        result = assemble(clip, encoded);
    } else {
        // Per joint: the parent's bind scale, the vertices' distance in the joint's units, and
        // the radius of the farthest vertex at or below it (what a rotation error swings).
        const std::vector<glm::mat4> models = rest_models(skeleton);
        const std::vector<float> distance = local_distances(skeleton, settings.vertex_distance * height);
        std::vector<float> reach(n, 0.0f);  // largest |translation| per joint
        for (std::size_t j = 0; j < n; ++j) {
            const std::int32_t p = skeleton.parent(j);
            joints[j].parent_scale = p >= 0 ? mean_scale(models[std::size_t(p)]) : 1.0f;
            joints[j].local_distance = distance[j];
            reach[j] = glm::length(skeleton.rest()[j].translation);
            const TrackSource& t = sources[j * 3];
            for (std::size_t k = 0; k < t.values.size() / 3; ++k)
                reach[j] = std::max(reach[j], std::sqrt(t.values[3 * k] * t.values[3 * k] + t.values[3 * k + 1] * t.values[3 * k + 1] +
                                                        t.values[3 * k + 2] * t.values[3 * k + 2]));
            const TrackSource& s = sources[j * 3 + 2];
            const glm::vec3 rs = glm::abs(skeleton.rest()[j].scale);
            joints[j].max_scale = std::max({rs.x, rs.y, rs.z});
            for (float v : s.values) joints[j].max_scale = std::max(joints[j].max_scale, std::abs(v));
        }
        for (std::size_t j = 0; j < n; ++j) joints[j].radius = joints[j].local_distance;
        // The smallest tolerance at or below each joint: an error there moves all of them.
        std::vector<float> below(n);
        for (std::size_t j = 0; j < n; ++j) below[j] = joints[j].tolerance;
        for (std::size_t j = n; j-- > 0;) {
            const std::int32_t p = skeleton.parent(j);
            if (p < 0) continue;
            JointInfo& parent = joints[std::size_t(p)];
            parent.radius = std::max(parent.radius, reach[j] + joints[j].max_scale * joints[j].radius);
            below[std::size_t(p)] = std::min(below[std::size_t(p)], below[j]);
        }
        // Start with each joint's segments allowed the whole tolerance below it; where the
        // measured error e of a joint's vertices is over its tolerance at a time, scale the
        // budgets of the segments around that time, in the joint's tracks and those of every
        // joint above it, by 0.95 tolerance / e (at least halving them), and encode those
        // tracks again. Scaling by what was measured rather than halving leaves about 2% less
        // on the CMU captures.
        std::vector<std::vector<double>> budgets(n * 3);
        for (std::size_t i = 0; i < budgets.size(); ++i) budgets[i].assign(segment_count(sources[i].frames()), below[i / 3]);
        std::vector<bool> dirty(n * 3, true);
        std::vector<std::vector<float>> shrink(n * 3);  // this round's factor per segment budget
        for (std::size_t i = 0; i < shrink.size(); ++i) shrink[i].assign(budgets[i].size(), 1.0f);
        constexpr int rounds = 12;
        for (int round = 0;; ++round) {
            for (std::size_t i = 0; i < n * 3; ++i) {
                if (!dirty[i]) continue;
                // The last round stores floats where the error is still over.
                encoded[i] = !sources[i].frames() ? Encoded{}
                             : round == rounds    ? raw(sources[i])
                                                  : encode_smallest(sources[i], joints[i / 3], budgets[i], settings.reduce_keys);
                dirty[i] = false;
            }
            result = assemble(clip, encoded);
            result.vertex_distance_ = settings.vertex_distance * height;
            if (round == rounds) break;
            bool over = false;
            visit_errors(clip, result, skeleton, [&](float t, std::size_t j, float e) {
                if (e <= joints[j].tolerance) return;
                over = true;
                const float f = std::max(0.5f, 0.95f * joints[j].tolerance / e);
                for (std::int32_t a = std::int32_t(j); a >= 0; a = skeleton.parent(std::size_t(a)))
                    for (std::size_t i = std::size_t(a) * 3; i < std::size_t(a) * 3 + 3; ++i) {
                        // The segments of the key interval around t.
                        const std::span<const float> ts = sources[i].times;
                        const std::size_t k =
                            ts.size() < 2 ? 0
                                          : std::min<std::size_t>(ts.size() - 2,
                                                                  std::size_t(std::max<std::ptrdiff_t>(
                                                                      0, std::upper_bound(ts.begin(), ts.end(), t) - ts.begin() - 1)));
                        for (std::size_t seg : {k / segment_keys, std::min(k + 1, ts.size() - 1) / segment_keys})
                            shrink[i][seg] = std::min(shrink[i][seg], f);
                    }
            });
            if (!over) break;
            for (std::size_t i = 0; i < n * 3; ++i)
                for (std::size_t s = 0; s < shrink[i].size(); ++s)
                    if (shrink[i][s] < 1.0f) budgets[i][s] *= shrink[i][s], shrink[i][s] = 1.0f, dirty[i] = true;
        }
    }
    result.height_ = height;
    result.tolerance_ = settings.tolerance * height;
    result.vertex_distance_ = settings.vertex_distance * height;
    result.lossless_ = settings.lossless;
    return result;
}

CompressedClip compress_clip(const Clip& clip, const Skeleton& skeleton, const CompressionSettings& settings) {
    return ClipCompressor::build(clip, skeleton, settings);
}

}  // namespace sinew::animation
