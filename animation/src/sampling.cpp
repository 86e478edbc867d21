#include <sinew/animation/sampling.hpp>
#include <sinew/animation/compressed_clip.hpp>

#include "quantize.hpp"
#include "simd4.hpp"
#include "wide.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace sinew::animation {

void SamplingContext::bind(const Clip& clip) {
    clip_ = &clip;
    compressed_ = nullptr;
    cursors_.assign(clip.track_count(), 0u);
    keys_.clear();
    segments_.clear();
}

void SamplingContext::bind(const CompressedClip& clip) {
    clip_ = nullptr;
    compressed_ = &clip;
    cursors_.assign(clip.track_count(), 0u);
    keys_.assign(clip.groups().size(), detail::DecodedKeys{});
    segments_.assign(clip.groups().size(), detail::DecodedSegment{});
    reset();
}

void SamplingContext::reset() {
    std::fill(cursors_.begin(), cursors_.end(), 0u);
    for (detail::DecodedKeys& k : keys_) k.held = ~0u, k.cursor = 0u;
    for (detail::DecodedSegment& g : segments_) g.segment = ~0u;
}

float wrap_time(float seconds, float duration, Wrap wrap) {
    if (!(duration > 0.0f) || !std::isfinite(seconds)) return 0.0f;
    if (wrap == Wrap::clamp) return std::clamp(seconds, 0.0f, duration);
    float t = std::fmod(seconds, duration);
    if (t < 0.0f) t += duration;
    return t;
}

glm::quat slerp_shortest(const glm::quat& q0, const glm::quat& q1, float t) {
    // Eberly, "A Fast and Accurate Algorithm for Computing SLERP" (2011): the slerp weights
    // sin(t a)/sin(a) as a polynomial in cos(a), last coefficient tuned (mu). Measured error
    // is about 2e-7 up to a 100 degree turn between keys and grows to 3e-5 near 180, so larger
    // turns (rare between keys) take the trigonometric path.
    constexpr float mu = 1.90110745351730037f;
    constexpr float u[8] = {1.f / (1 * 3), 1.f / (2 * 5), 1.f / (3 * 7),  1.f / (4 * 9),
                            1.f / (5 * 11), 1.f / (6 * 13), 1.f / (7 * 15), mu / (8 * 17)};
    constexpr float v[8] = {1.f / 3, 2.f / 5, 3.f / 7, 4.f / 9, 5.f / 11, 6.f / 13, 7.f / 15, mu * 8 / 17};
    float x = q0.w * q1.w + q0.x * q1.x + q0.y * q1.y + q0.z * q1.z;
    float sign = x >= 0.0f ? 1.0f : -1.0f;
    x *= sign;
    if (x < 0.64f) {
        float angle = std::acos(x);
        float inv = 1.0f / std::sin(angle);
        float cd = std::sin((1.0f - t) * angle) * inv, ct = sign * std::sin(t * angle) * inv;
        return glm::quat(q0.w * cd + q1.w * ct, q0.x * cd + q1.x * ct, q0.y * cd + q1.y * ct,
                         q0.z * cd + q1.z * ct);
    }
    float xm1 = x - 1.0f;
    float d = 1.0f - t;
    float tt = t * t, dd = d * d;
    float bt = 1.0f, bd = 1.0f;
    // Keys a few frames apart turn by a few degrees: below 16 degrees (x > 0.99) the terms
    // fall by |x - 1| < 0.01 each, so 4 plain terms reach float precision and halve the
    // dependency chain.
    if (x > 0.99f) {
        for (int i = 3; i >= 0; --i) {
            const float ui = 1.0f / float((i + 1) * (2 * i + 3)), vi = float(i + 1) / float(2 * i + 3);
            bt = 1.0f + (ui * tt - vi) * xm1 * bt;
            bd = 1.0f + (ui * dd - vi) * xm1 * bd;
        }
        float ct = sign * t * bt, cd = d * bd;
        return glm::quat(q0.w * cd + q1.w * ct, q0.x * cd + q1.x * ct, q0.y * cd + q1.y * ct,
                         q0.z * cd + q1.z * ct);
    }
    for (int i = 7; i >= 0; --i) {
        bt = 1.0f + (u[i] * tt - v[i]) * xm1 * bt;
        bd = 1.0f + (u[i] * dd - v[i]) * xm1 * bd;
    }
    float ct = sign * t * bt;
    float cd = d * bd;
    return glm::quat(q0.w * cd + q1.w * ct, q0.x * cd + q1.x * ct, q0.y * cd + q1.y * ct,
                     q0.z * cd + q1.z * ct);
}

namespace {

// Finds k with times[k] <= t < times[k + 1] (0 <= k < n - 1), starting from the cursor:
// forward play moves it by at most a key or two, anything else is a binary search.
inline std::uint32_t find_key(const float* times, std::uint32_t n, float t, std::uint32_t cursor) {
    std::uint32_t k = cursor;
    if (k + 1 < n && times[k] <= t) {
        if (t < times[k + 1]) return k;
        if (k + 2 < n && t < times[k + 2]) return k + 1;
    }
    const float* it = std::upper_bound(times, times + n, t);
    std::uint32_t i = std::uint32_t(it - times);
    return i == 0 ? 0 : std::min(i - 1, n - 2);
}

inline glm::vec3 hermite(const glm::vec3& p0, const glm::vec3& m0, const glm::vec3& p1,
                         const glm::vec3& m1, float s) {
    float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
}

inline glm::quat hermite(const glm::quat& p0, const glm::quat& m0, const glm::quat& p1,
                         const glm::quat& m1, float s) {
    float s2 = s * s, s3 = s2 * s;
    glm::quat q = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
                  (s3 - s2) * m1;
    return glm::normalize(q);
}

inline glm::vec3 interpolate(const glm::vec3& a, const glm::vec3& b, float s) { return a + (b - a) * s; }
inline glm::quat interpolate(const glm::quat& a, const glm::quat& b, float s) { return slerp_shortest(a, b, s); }

template <class V>
inline V sample(const TrackHeader& h, const float* all_times, const V* all_values, std::uint32_t& cursor,
                float t, const V& rest) {
    const std::uint32_t n = h.key_count;
    if (n == 0) return rest;
    const float* times = all_times + h.first_time;
    const V* values = all_values + h.first_value;
    const bool cubic = h.interpolation == Interpolation::cubic;
    if (n == 1 || t <= times[0]) return values[cubic ? 1 : 0];
    if (t >= times[n - 1]) return values[cubic ? 3 * (n - 1) + 1 : n - 1];
    std::uint32_t k = find_key(times, n, t, cursor);
    cursor = k;
    float t0 = times[k], t1 = times[k + 1];
    float dt = t1 - t0;
    float s = dt > 0.0f ? (t - t0) / dt : 1.0f;
    switch (h.interpolation) {
    case Interpolation::step:
        return values[k];
    case Interpolation::linear:
        return interpolate(values[k], values[k + 1], s);
    case Interpolation::cubic:
        // glTF layout per key: in-tangent, value, out-tangent; tangents are per second.
        return hermite(values[3 * k + 1], values[3 * k + 2] * dt, values[3 * (k + 1) + 1],
                       values[3 * (k + 1)] * dt, s);
    }
    return values[k];
}

// T, R and S linear on one time array with at least two keys: the sampler's common case.
inline bool shared_linear(const TrackHeader* h) {
    return h[0].first_time == h[1].first_time && h[0].first_time == h[2].first_time &&
           h[0].key_count == h[1].key_count && h[0].key_count == h[2].key_count && h[0].key_count > 1 &&
           h[0].interpolation == Interpolation::linear && h[1].interpolation == Interpolation::linear &&
           h[2].interpolation == Interpolation::linear;
}

struct Key {
    std::uint32_t k;  // times[k] <= t < times[k + 1]
    float s;          // (t - times[k]) / (times[k + 1] - times[k]), 0 before the first key, 1 after the last
};

inline Key locate(const float* ts, std::uint32_t keys, float t, std::uint32_t cursor) {
    if (t <= ts[0]) return {0, 0.0f};
    if (t >= ts[keys - 1]) return {keys - 2, 1.0f};
    const std::uint32_t k = find_key(ts, keys, t, cursor);
    const float dt = ts[k + 1] - ts[k];
    return {k, dt > 0.0f ? (t - ts[k]) / dt : 1.0f};
}

// slerp_shortest of 4 key pairs (q[i][0], q[i][1]) at s[i], one joint per lane, into
// out[i].rotation. Eberly's polynomial, 4 terms when every lane turns by less than 16 degrees,
// else all 8 (both at float precision). false, writing nothing, when a pair turns by more
// than about 100 degrees (the polynomial's range): the caller takes the scalar path for those.
// s == 1 gives the second key exactly, as the scalar path does.
// The same on quaternions already in lanes: a* and b* hold x, y, z, w of the 4 joints.
SINEW_SIMD_INLINE bool slerp4_lanes(simd::f4 ax, simd::f4 ay, simd::f4 az, simd::f4 aw, simd::f4 bx, simd::f4 by,
                                    simd::f4 bz, simd::f4 bw, const simd::f4 t, Transform* out);

inline bool slerp4(const glm::quat* const (&q)[4], const float (&s)[4], Transform* out) {
    using simd::f4;
    f4 ax = simd::load4(&q[0][0].x), ay = simd::load4(&q[1][0].x), az = simd::load4(&q[2][0].x),
       aw = simd::load4(&q[3][0].x);
    f4 bx = simd::load4(&q[0][1].x), by = simd::load4(&q[1][1].x), bz = simd::load4(&q[2][1].x),
       bw = simd::load4(&q[3][1].x);
    simd::transpose(ax, ay, az, aw);
    simd::transpose(bx, by, bz, bw);
    return slerp4_lanes(ax, ay, az, aw, bx, by, bz, bw, simd::load4(s), out);
}

SINEW_SIMD_INLINE bool slerp4_lanes(simd::f4 ax, simd::f4 ay, simd::f4 az, simd::f4 aw, simd::f4 bx, simd::f4 by,
                                    simd::f4 bz, simd::f4 bw, const simd::f4 t, Transform* out) {
    using simd::f4;
    using simd::i4;
    f4 x = aw * bw + ax * bx + ay * by + az * bz;
    const i4 negative = x < f4{};
    const f4 sign = simd::select(negative, simd::splat(1.0f), simd::splat(-1.0f));
    x *= sign;
    const i4 wide = x < simd::splat(0.64f);
    if (wide[0] | wide[1] | wide[2] | wide[3]) return false;
    constexpr float mu = 1.90110745351730037f;
    constexpr float u[8] = {1.f / (1 * 3), 1.f / (2 * 5), 1.f / (3 * 7),  1.f / (4 * 9),
                            1.f / (5 * 11), 1.f / (6 * 13), 1.f / (7 * 15), mu / (8 * 17)};
    constexpr float v[8] = {1.f / 3, 2.f / 5, 3.f / 7, 4.f / 9, 5.f / 11, 6.f / 13, 7.f / 15, mu * 8 / 17};
    const f4 one = simd::splat(1.0f);
    const f4 xm1 = x - one, d = one - t, tt = t * t, dd = d * d;
    f4 bt = one, bd = one;
    const i4 close = x > simd::splat(0.99f);
    if (close[0] & close[1] & close[2] & close[3]) {
        // Every lane turns by less than 16 degrees: 4 terms reach float precision, as in the
        // scalar version (the same terms, so the same bits), and halve the dependency chain.
#pragma GCC unroll 4
        for (int i = 3; i >= 0; --i) {
            bt = one + (simd::splat(u[i]) * tt - simd::splat(v[i])) * xm1 * bt;
            bd = one + (simd::splat(u[i]) * dd - simd::splat(v[i])) * xm1 * bd;
        }
    } else {
#pragma GCC unroll 8
        for (int i = 7; i >= 0; --i) {
            bt = one + (simd::splat(u[i]) * tt - simd::splat(v[i])) * xm1 * bt;
            bd = one + (simd::splat(u[i]) * dd - simd::splat(v[i])) * xm1 * bd;
        }
    }
    const f4 ct = sign * t * bt, cd = d * bd;
    const i4 end = t == one;
    f4 rx = simd::select(end, ax * cd + bx * ct, bx), ry = simd::select(end, ay * cd + by * ct, by),
       rz = simd::select(end, az * cd + bz * ct, bz), rw = simd::select(end, aw * cd + bw * ct, bw);
    simd::transpose(rx, ry, rz, rw);
    simd::store4(&out[0].rotation.x, rx);
    simd::store4(&out[1].rotation.x, ry);
    simd::store4(&out[2].rotation.x, rz);
    simd::store4(&out[3].rotation.x, rw);
    return true;
}

}  // namespace

bool SamplingJob::validate() const {
    if (!context || (clip == nullptr) == (compressed == nullptr)) return false;
    if (compressed) {
        const std::size_t n = compressed->joint_count();
        return context->compressed() == compressed && rest.size() >= n && output.size() >= n &&
               context->cursors().size() == compressed->track_count();
    }
    if (context->clip() != clip) return false;
    std::size_t n = clip->joint_count();
    return rest.size() >= n && output.size() >= n && context->cursors().size() == clip->track_count();
}

namespace {

SINEW_SIMD_INLINE void run_job(const SamplingJob& job) {
    const float t = wrap_time(job.time, job.clip->duration(), job.wrap);
    const TrackHeader* tracks = job.clip->tracks().data();
    const float* times = job.clip->times().data();
    const glm::vec3* translations = job.clip->translations().data();
    const glm::quat* rotations = job.clip->rotations().data();
    const glm::vec3* scales = job.clip->scales().data();
    std::uint32_t* cursors = job.context->cursors().data();
    const std::size_t n = job.clip->joint_count();
    Transform* out = job.output.data();
    // Joints keyed at the same times share one time array (Clip::add_times): their key and
    // fraction are found once. The key is unique for a time (the last with times[k] <= t), so
    // reusing it gives what a search would.
    const float* last_times = nullptr;
    std::uint32_t last_count = 0;
    Key last_key{0, 0.0f};
    auto key_for = [&](const TrackHeader& h, std::uint32_t cursor) {
        const float* ts = times + h.first_time;
        if (ts != last_times || h.key_count != last_count) {
            last_key = locate(ts, h.key_count, t, cursor);
            last_times = ts;
            last_count = h.key_count;
        }
        return last_key;
    };
    std::size_t j = 0;
    while (j < n) {
        const TrackHeader* h = tracks + 3 * j;
        std::uint32_t* c = cursors + 3 * j;
        // The usual case, 4 joints at a time: T, R and S linear on one shared time array. One
        // key search and one division serve a joint's three tracks; the 4 rotations are
        // interpolated together, one joint per lane.
        if (j + 4 <= n && shared_linear(h) && shared_linear(h + 3) && shared_linear(h + 6) && shared_linear(h + 9)) {
            const glm::quat* r0[4];
            float s[4];
            for (int i = 0; i < 4; ++i) {
                const TrackHeader* hi = h + 3 * i;
                const Key key = key_for(hi[0], c[3 * i]);
                c[3 * i] = c[3 * i + 1] = c[3 * i + 2] = key.k;
                s[i] = key.s;
                const simd::f4 si = simd::splat(key.s);
                const float* tv = &translations[hi[0].first_value + key.k].x;
                const float* sv = &scales[hi[2].first_value + key.k].x;
                simd::f4 t0, t1, s0, s1;
                simd::load_pair3(tv, t0, t1);
                simd::load_pair3(sv, s0, s1);
                simd::store3(&out[j + i].translation.x, t0 + (t1 - t0) * si);
                simd::store3(&out[j + i].scale.x, s0 + (s1 - s0) * si);
                r0[i] = rotations + hi[1].first_value + key.k;
            }
            if (!slerp4(r0, s, out + j))
                for (int i = 0; i < 4; ++i)
                    out[j + i].rotation = s[i] == 1.0f ? r0[i][1] : slerp_shortest(r0[i][0], r0[i][1], s[i]);
            j += 4;
            continue;
        }
        if (shared_linear(h)) {
            const Key key = key_for(h[0], c[0]);
            c[0] = c[1] = c[2] = key.k;
            const float s = key.s;
            const glm::vec3* tv = translations + h[0].first_value + key.k;
            const glm::quat* rv = rotations + h[1].first_value + key.k;
            const glm::vec3* sv = scales + h[2].first_value + key.k;
            out[j].translation = tv[0] + (tv[1] - tv[0]) * s;
            out[j].rotation = s == 1.0f ? rv[1] : slerp_shortest(rv[0], rv[1], s);
            out[j].scale = sv[0] + (sv[1] - sv[0]) * s;
            ++j;
            continue;
        }
        const Transform& r = job.rest[j];
        out[j].translation = sample(h[0], times, translations, c[0], t, r.translation);
        out[j].rotation = sample(h[1], times, rotations, c[1], t, r.rotation);
        out[j].scale = sample(h[2], times, scales, c[2], t, r.scale);
        ++j;
    }
}


// ---- The runtime clip (CompressedClip) ----

SINEW_SIMD_INLINE std::uint64_t read64(const std::uint8_t* p) {
    std::uint64_t v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// Key `key` of a quantized track: 3 components of `bits` bits from one unaligned 64-bit read
// (3 x 19 bits plus a 7-bit shift fit), each min + q * step.
SINEW_SIMD_INLINE void decode3(const CompressedTrack& track, const float* values, const std::uint8_t* packed,
                               std::uint32_t key, float* out) {
    const std::uint32_t bits = track.bits;
    const std::uint64_t at = std::uint64_t(track.data) + std::uint64_t(key) * 3u * bits;
    const std::uint64_t word = read64(packed + (at >> 3)) >> (at & 7u);
    const std::uint32_t mask = (1u << bits) - 1u;
    const float* range = values + track.values;  // min x, y, z, step x, y, z
    out[0] = detail::dequantize(range[0], std::uint32_t(word) & mask, range[3]);
    out[1] = detail::dequantize(range[1], std::uint32_t(word >> bits) & mask, range[4]);
    out[2] = detail::dequantize(range[2], std::uint32_t(word >> (2 * bits)) & mask, range[5]);
}

// Key `key` of a segmented track: its segment's record (detail::bits_mask), bit count,
// rebuilt component (rotations) and first bit in packed(): its group of 8's byte plus the
// bytes of the segments before it in the group.
struct SegmentKey {
    const std::uint8_t* record;
    std::uint32_t bits;
    int rebuilt;
    std::uint64_t at;
};

SINEW_SIMD_INLINE SegmentKey segment_key(const CompressedTrack& track, const CompressedClip& clip, std::uint32_t key) {
    constexpr std::uint32_t keys = CompressedClip::segment_keys, bytes_per_bit = keys * 3 / 8;
    const std::uint32_t s = key / keys;
    const std::uint8_t* record = clip.segments().data() + 8 * (std::size_t(track.data) + s);
    const std::uint32_t bits = record[3] & detail::bits_mask;
    const std::uint64_t byte = std::uint64_t(clip.segment_offsets()[track.index + (s >> 3)]) + record[7] * bytes_per_bit;
    return {record, bits, record[3] >> detail::rebuilt_shift, byte * 8u + std::uint64_t(key % keys) * 3u * bits};
}

// The 3 stored components of key `key`; returns the segment's rebuilt component.
SINEW_SIMD_INLINE int decode_segmented(const CompressedTrack& track, const CompressedClip& clip, std::uint32_t key,
                                       float* out) {
    const SegmentKey k = segment_key(track, clip, key);
    const std::uint64_t word = read64(clip.packed().data() + (k.at >> 3)) >> (k.at & 7u);
    const std::uint32_t mask = (1u << k.bits) - 1u;
    const float* range = clip.values().data() + track.values;  // min x, y, z, unit x, y, z
    for (int c = 0; c < 3; ++c) {
        float lo, step;
        detail::segment_range(range[c], range[3 + c], k.record[c], k.record[4 + c], k.bits, lo, step);
        out[c] = detail::dequantize(lo, std::uint32_t(word >> (c * int(k.bits))) & mask, step);
    }
    return k.rebuilt;
}

// A segmented rotation key as x, y, z, w.
SINEW_SIMD_INLINE void decode_rotation(const CompressedTrack& track, const CompressedClip& clip, std::uint32_t key,
                                       float* out) {
    const int rebuilt = decode_segmented(track, clip, key, out);
    detail::rotation_from_xyz(out);
    if (rebuilt) detail::place_rebuilt(out, rebuilt);
}

struct StoredPair {
    std::uint32_t a, b;  // stored key indices
    float s;
};

// The stored keys of a key-reduced track around a frame interval of its time array: the last
// kept key at or before its start and the first kept one after it (frame 0 and the last frame
// are always kept), by the key mask and its running counts.
SINEW_SIMD_INLINE StoredPair stored_pair(const CompressedTrack& track, const CompressedClip& clip, const float* ts,
                                         const Key& key, float t) {
    const std::uint64_t* words = clip.keep_words().data() + track.index;
    const std::uint32_t* ranks = clip.keep_ranks().data() + track.index;
    const std::uint32_t k = key.k;
    std::uint32_t w = k >> 6;
    std::uint64_t m = words[w] & (~std::uint64_t(0) >> (63u - (k & 63u)));
    while (!m) m = words[--w];
    const std::uint32_t a = w * 64u + 63u - std::uint32_t(__builtin_clzll(m));
    const std::uint32_t stored = ranks[w] + std::uint32_t(__builtin_popcountll(m)) - 1u;
    const std::uint32_t next = k + 1;
    w = next >> 6;
    m = words[w] & (~std::uint64_t(0) << (next & 63u));
    while (!m) m = words[++w];
    const std::uint32_t b = w * 64u + std::uint32_t(__builtin_ctzll(m));
    const float tc = std::clamp(t, ts[0], ts[track.frames - 1]);
    const float dt = ts[b] - ts[a];
    return {stored, stored + 1, dt > 0.0f ? std::clamp((tc - ts[a]) / dt, 0.0f, 1.0f) : 1.0f};
}

// One track at t as the pair of values the interpolation takes: a, b (C floats each) and s.
// Values that need no interpolation (rest, constant, step, cubic) come back as a == b, s = 1,
// which the lerp and slerp give back exactly.
template <int C>
SINEW_SIMD_INLINE void track_pair(const CompressedTrack& track, const CompressedClip& clip, const float* times,
                                  const Key& key, float t, const float* rest, float* a, float* b, float& s) {
    const float* values = clip.values().data();
    auto both = [&](const float* v) {
        for (int c = 0; c < C; ++c) a[c] = b[c] = v[c];
        s = 1.0f;
    };
    switch (track.format) {
    case CompressedTrack::rest:
        return both(rest);
    case CompressedTrack::constant:
        return both(values + track.values);
    case CompressedTrack::raw: {
        const float* ts = times + track.first_time;
        const float* v = values + track.values;
        const std::uint32_t n = track.frames;
        if (track.interpolation == Interpolation::cubic) {
            if (n == 1 || t <= ts[0]) return both(v + C);
            if (t >= ts[n - 1]) return both(v + (3 * (n - 1) + 1) * C);
            const float dt = ts[key.k + 1] - ts[key.k];
            const float* k0 = v + 3 * key.k * C;  // in, value, out of key k; then key k + 1
            float r[C];
            const float u = key.s, u2 = u * u, u3 = u2 * u;
            const float h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
            for (int c = 0; c < C; ++c)
                r[c] = h00 * k0[C + c] + h10 * (k0[2 * C + c] * dt) + h01 * k0[4 * C + c] + h11 * (k0[3 * C + c] * dt);
            if constexpr (C == 4) {
                const float len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
                // As glm::normalize in the Clip's sampler: no length (keys q and -q with zero
                // tangents meet at 0) gives the identity, not a division by 0.
                if (len > 0.0f)
                    for (int c = 0; c < C; ++c) r[c] /= len;
                else
                    r[0] = r[1] = r[2] = 0.0f, r[3] = 1.0f;
            }
            return both(r);
        }
        if (n == 1) return both(v);
        const StoredPair p{key.k, key.k + 1, key.s};
        if (track.interpolation == Interpolation::step) return both(v + (p.s >= 1.0f ? p.b : p.a) * C);
        for (int c = 0; c < C; ++c) a[c] = v[p.a * C + c], b[c] = v[p.b * C + c];
        s = p.s;
        return;
    }
    case CompressedTrack::segmented: {
        auto decode = [&](std::uint32_t k, float* out) {
            if constexpr (C == 4)
                decode_rotation(track, clip, k, out);
            else
                decode_segmented(track, clip, k, out);
        };
        if (track.interpolation == Interpolation::step) {
            decode(key.s >= 1.0f ? key.k + 1 : key.k, a);
            for (int c = 0; c < C; ++c) b[c] = a[c];
            s = 1.0f;
            return;
        }
        decode(key.k, a);
        decode(key.k + 1, b);
        s = key.s;
        return;
    }
    case CompressedTrack::quantized: {
        const StoredPair p = stored_pair(track, clip, times + track.first_time, key, t);
        const std::uint8_t* packed = clip.packed().data();
        if (track.interpolation == Interpolation::step) {
            decode3(track, values, packed, p.s >= 1.0f ? p.b : p.a, a);
            if constexpr (C == 4) detail::rotation_from_xyz(a);
            for (int c = 0; c < C; ++c) b[c] = a[c];
            s = 1.0f;
            return;
        }
        decode3(track, values, packed, p.a, a);
        decode3(track, values, packed, p.b, b);
        if constexpr (C == 4) {
            detail::rotation_from_xyz(a);
            detail::rotation_from_xyz(b);
        }
        s = p.s;
        return;
    }
    }
}

// Segment `segment` of a segmented track unpacked into g's track slot `slot` (3 x joint in the
// group + channel) for key_lanes: its min and step as lanes x, y, z (lane 3 is junk), its bit
// count, rebuilt component and first key's bit in packed().
// The same arithmetic as decode_segmented, so the same bits. values() is padded so the
// 4-float loads stay inside.
SINEW_SIMD_INLINE void unpack_segment(const CompressedTrack& track, const CompressedClip& clip, std::uint32_t segment,
                                      detail::DecodedSegment& g, int slot) {
    typedef std::uint8_t u8x16 __attribute__((vector_size(16)));
    typedef std::uint16_t u16x8 __attribute__((vector_size(16)));
    typedef std::uint64_t u64x2 __attribute__((vector_size(16)));
    const SegmentKey k = segment_key(track, clip, segment * CompressedClip::segment_keys);
    // The record's 8 bytes widened to m x, y, z, code and e x, y, z, offset: one 8-byte load
    // and unpacks (a memcpy into a vector would go through the stack).
    const u8x16 b = u8x16(u64x2{read64(k.record), 0});
    const u16x8 w = u16x8(__builtin_shufflevector(b, u8x16{}, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23));
    const simd::i4 m = simd::i4(__builtin_shufflevector(w, u16x8{}, 0, 8, 1, 9, 2, 10, 3, 11));
    const simd::i4 e = simd::i4(__builtin_shufflevector(w, u16x8{}, 4, 12, 5, 13, 6, 14, 7, 15));
    const float* range = clip.values().data() + track.values;
    const simd::f4 unit = simd::load4(range + 3);
    simd::store3(&g.lanes[slot][0], simd::load4(range) + unit * __builtin_convertvector(m, simd::f4));
    simd::store3(&g.lanes[slot][3], unit * __builtin_convertvector(e, simd::f4) * simd::splat(detail::inverse_top[k.bits]));
    const int joint = slot / 3, channel = slot % 3;
    g.first_bit[channel][joint] = k.at;
    g.bits[channel][joint] = k.bits;
    if (channel == 1) g.rebuilt[joint] = std::uint8_t(k.rebuilt);
}

// Key `within` (0..segment_keys - 1) of the segment unpacked in track slot `slot`, its
// quantized x, y, z (lane 3 is 0).
SINEW_SIMD_INLINE simd::i4 key_bits(const detail::DecodedSegment& g, int slot, const std::uint8_t* packed,
                                    std::uint32_t within) {
    const int joint = slot / 3, channel = slot % 3;
    const std::uint32_t bits = g.bits[channel][joint], mask = (1u << bits) - 1u;
    const std::uint64_t at = g.first_bit[channel][joint] + std::uint64_t(within) * 3u * bits;
    const std::uint64_t word = read64(packed + (at >> 3)) >> (at & 7u);
    return simd::i4{std::int32_t(std::uint32_t(word) & mask), std::int32_t(std::uint32_t(word >> bits) & mask),
                    std::int32_t(std::uint32_t(word >> (2 * bits)) & mask), 0};
}

// The same for the 4 joints' tracks of one channel at once, in 4-lane 64-bit vectors: what the
// AVX2 level compiles to variable shifts (the 4 reads stay scalar loads).
SINEW_SIMD_INLINE void key_bits4(const detail::DecodedSegment& g, int channel, const std::uint8_t* packed,
                                 std::uint32_t within, simd::i4 (&q)[4]) {
    typedef std::uint64_t u64x4 __attribute__((vector_size(32)));
    typedef std::uint32_t u32x4 __attribute__((vector_size(16)));
    u32x4 bits32;
    u64x4 first;
    std::memcpy(&bits32, g.bits[channel], sizeof bits32);
    std::memcpy(&first, g.first_bit[channel], sizeof first);
    const u64x4 bits = __builtin_convertvector(bits32, u64x4);
    const u64x4 at = first + __builtin_convertvector(bits32 * (3u * within), u64x4);  // a 32-bit product
    const u64x4 byte = at >> 3;
    const u64x4 word = u64x4{read64(packed + byte[0]), read64(packed + byte[1]), read64(packed + byte[2]),
                             read64(packed + byte[3])} >>
                       (at & 7u);
    const u64x4 mask = (u64x4{1, 1, 1, 1} << bits) - 1u;
    const u64x4 xy = (word & mask) | (((word >> bits) & mask) << 32);
    const u64x4 z = (word >> (bits + bits)) & mask;
    // Per 64-bit pair: x | y << 32, then z (< 2^19, high half 0): the joint's x, y, z, 0.
    const u64x4 even = __builtin_shufflevector(xy, z, 0, 4, 2, 6), odd = __builtin_shufflevector(xy, z, 1, 5, 3, 7);
    typedef std::uint64_t u64x2 __attribute__((vector_size(16)));
    q[0] = simd::i4(u64x2{even[0], even[1]});
    q[1] = simd::i4(u64x2{odd[0], odd[1]});
    q[2] = simd::i4(u64x2{even[2], even[3]});
    q[3] = simd::i4(u64x2{odd[2], odd[3]});
}

// The value of a track slot's key from its quantized components.
SINEW_SIMD_INLINE simd::f4 key_value(const detail::DecodedSegment& g, int slot, const simd::i4& q) {
    return simd::load4(&g.lanes[slot][0]) + __builtin_convertvector(q, simd::f4) * simd::load4(&g.lanes[slot][3]);
}

// One key of the 4 joints of a lanes group into k.keys[slot]: the 4 translations, the 4
// rotations in lanes (x, y, z, w of the 4 joints, w rebuilt) and the 4 scales. 4-float loads
// of the last translation and scale read into what follows, within the struct.
// Only segmented tracks' lanes are meaningful; the sampler takes the others from the clip's
// constants or the job's rest every frame.
template <bool Wide>
SINEW_SIMD_INLINE void decode_group_key(const CompressedClip& clip, const CompressedTrack* h, std::uint32_t key,
                                        detail::DecodedKeys& k, detail::DecodedSegment& g, std::uint32_t slot) {
    using simd::f4;
    using simd::i4;
    const std::uint32_t segment = key / CompressedClip::segment_keys, within = key % CompressedClip::segment_keys;
    if (segment != g.segment) {
        for (int track = 0; track < 12; ++track)
            if (h[track].format == CompressedTrack::segmented) unpack_segment(h[track], clip, segment, g, track);
        g.segment = segment;
    }
    const std::uint8_t* packed = clip.packed().data();
    float* out = k.keys[slot];
    i4 bits[3][4];
    if constexpr (Wide) {
        for (int c = 0; c < 3; ++c) key_bits4(g, c, packed, within, bits[c]);
    }
    auto quantized = [&](int i, int c) {
        if constexpr (Wide) return bits[c][i];
        else return key_bits(g, 3 * i + c, packed, within);
    };
    f4 q[4];
    i4 rebuilt{};
    int placed = 0;
    for (int i = 0; i < 4; ++i) {
        if (h[3 * i].format == CompressedTrack::segmented) simd::store3(out + 3 * i, key_value(g, 3 * i, quantized(i, 0)));
        if (h[3 * i + 2].format == CompressedTrack::segmented)
            simd::store3(out + 28 + 3 * i, key_value(g, 3 * i + 2, quantized(i, 2)));
        if (h[3 * i + 1].format == CompressedTrack::segmented) {
            q[i] = key_value(g, 3 * i + 1, quantized(i, 1));
            placed |= g.rebuilt[i];
            rebuilt[i] = -1;
        } else {
            q[i] = f4{0.0f, 0.0f, 0.0f, 1.0f};  // any unit rotation: the lane's output is replaced
        }
    }
    simd::transpose(q[0], q[1], q[2], q[3]);
    // w = sqrt(1 - x^2 - y^2 - z^2) in the decoded lanes, as detail::rotation_from_xyz.
    const f4 n = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    const f4 one = simd::splat(1.0f);
    const i4 outside = (n >= one) & rebuilt;
    if (outside[0] | outside[1] | outside[2] | outside[3]) {
        const f4 inv = one / simd::sqrt4(simd::select(outside, one, n));
        for (int c = 0; c < 3; ++c) q[c] = simd::select(outside, q[c], q[c] * inv);
    }
    q[3] = simd::select(rebuilt, q[3], simd::select(outside, simd::sqrt4(one - n), f4{}));
    if (placed) {  // a segment near a half turn rebuilt x, y or z (rare): put them in place
        simd::transpose(q[0], q[1], q[2], q[3]);
        for (int i = 0; i < 4; ++i) {
            const int code = h[3 * i + 1].format == CompressedTrack::segmented ? g.rebuilt[i] : 0;
            if (!code) continue;
            float v[4];
            std::memcpy(v, &q[i], sizeof v);
            detail::place_rebuilt(v, code);
            std::memcpy(&q[i], v, sizeof v);
        }
        simd::transpose(q[0], q[1], q[2], q[3]);
    }
    for (int c = 0; c < 4; ++c) simd::store4(out + 12 + 4 * c, q[c]);
}

// What slerp4_lanes leaves to the caller (a turn past its range): the 4 lanes' pairs one at a
// time, at s[i] (1: the second key exactly).
inline void slerp_lanes_scalar(const float* qa, const float* qb, simd::f4 s, Transform* out) {
    for (int i = 0; i < 4; ++i) {
        const glm::quat ra(qa[12 + i], qa[i], qa[4 + i], qa[8 + i]), rb(qb[12 + i], qb[i], qb[4 + i], qb[8 + i]);
        out[i].rotation = s[i] == 1.0f ? rb : slerp_shortest(ra, rb, s[i]);
    }
}

// 4 joints on the fast path, one key for all: the two keys around the time come from the
// context's group (`k`, `g`), decoding only what the last call did not leave there. Translations and
// scales lerped from their lanes, the 4 rotations slerped in lanes; tracks that are not
// segmented copied from the clip's constants or `rest`.
template <bool Wide>
SINEW_SIMD_INLINE void sample_group(const CompressedClip& clip, const CompressedTrack* h, const Key& key, bool full,
                                    const Transform* rest, Transform* out, detail::DecodedKeys& k,
                                    detail::DecodedSegment& g) {
    using simd::f4;
    std::uint32_t first;  // the slot holding key.k; the other holds key.k + 1
    if (k.held != ~0u && k.held >> 1 == key.k) {
        first = k.held & 1u;
    } else if (k.held != ~0u && (k.held >> 1) + 1 == key.k) {  // one key on: the old second is the new first
        first = (k.held & 1u) ^ 1u;
        decode_group_key<Wide>(clip, h, key.k + 1, k, g, first ^ 1u);
    } else {
        first = 0;
        decode_group_key<Wide>(clip, h, key.k, k, g, 0);
        decode_group_key<Wide>(clip, h, key.k + 1, k, g, 1);
    }
    k.held = 2 * key.k + first;
    const float* a = k.keys[first];
    const float* b = k.keys[first ^ 1u];
    const float* values = clip.values().data();
    const f4 s = simd::splat(key.s);
    const float *qa = a + 12, *qb = b + 12;
    if (full) {
        // Every track segmented: the same arithmetic as below, without a header in sight.
        for (int i = 0; i < 4; ++i) {
            const f4 ta = simd::load4(a + 3 * i), sa = simd::load4(a + 28 + 3 * i);
            simd::store3(&out[i].translation.x, ta + (simd::load4(b + 3 * i) - ta) * s);
            simd::store3(&out[i].scale.x, sa + (simd::load4(b + 28 + 3 * i) - sa) * s);
        }
        if (!slerp4_lanes(simd::load4(qa), simd::load4(qa + 4), simd::load4(qa + 8), simd::load4(qa + 12), simd::load4(qb),
                          simd::load4(qb + 4), simd::load4(qb + 8), simd::load4(qb + 12), s, out))
            slerp_lanes_scalar(qa, qb, s, out);
        return;
    }
    alignas(16) float sr[4];
    // The rotations the lanes do not interpolate, read before the slerp writes all 4 (`rest`
    // may be the output itself: sampling in place).
    glm::quat held[4];
    for (int i = 0; i < 4; ++i) {
        const CompressedTrack& hr = h[3 * i + 1];
        if (hr.format != CompressedTrack::segmented)
            std::memcpy(&held[i].x, hr.format == CompressedTrack::constant ? values + hr.values : &rest[i].rotation.x,
                        4 * sizeof(float));
    }
    for (int i = 0; i < 4; ++i) {
        const CompressedTrack &ht = h[3 * i], &hr = h[3 * i + 1], &hs = h[3 * i + 2];
        if (ht.format == CompressedTrack::segmented) {
            const f4 ta = simd::load4(a + 3 * i);
            simd::store3(&out[i].translation.x, ta + (simd::load4(b + 3 * i) - ta) * s);
        } else {
            std::memmove(&out[i].translation.x, ht.format == CompressedTrack::constant ? values + ht.values : &rest[i].translation.x,
                        3 * sizeof(float));
        }
        if (hs.format == CompressedTrack::segmented) {
            const f4 sa = simd::load4(a + 28 + 3 * i);
            simd::store3(&out[i].scale.x, sa + (simd::load4(b + 28 + 3 * i) - sa) * s);
        } else {
            std::memmove(&out[i].scale.x, hs.format == CompressedTrack::constant ? values + hs.values : &rest[i].scale.x,
                        3 * sizeof(float));
        }
        sr[i] = hr.format == CompressedTrack::segmented ? key.s : 1.0f;
    }
    if (!slerp4_lanes(simd::load4(qa), simd::load4(qa + 4), simd::load4(qa + 8), simd::load4(qa + 12), simd::load4(qb),
                      simd::load4(qb + 4), simd::load4(qb + 8), simd::load4(qb + 12), simd::load4(sr), out))
        slerp_lanes_scalar(qa, qb, simd::load4(sr), out);
    for (int i = 0; i < 4; ++i)
        if (h[3 * i + 1].format != CompressedTrack::segmented) out[i].rotation = held[i];
}

template <bool Wide>
SINEW_SIMD_INLINE void run_compressed(const SamplingJob& job, detail::DecodedKeys* keys, detail::DecodedSegment* segments) {
    const CompressedClip& clip = *job.compressed;
    const float t = wrap_time(job.time, clip.duration(), job.wrap);
    const CompressedTrack* tracks = clip.tracks().data();
    const float* times = clip.times().data();
    std::uint32_t* cursors = job.context->cursors().data();
    const std::size_t n = clip.joint_count();
    Transform* out = job.output.data();
    // Tracks on one time array find their key once, as in run_job.
    std::uint32_t last_first = ~0u, last_count = 0;
    Key last_key{0, 0.0f};
    auto key_for = [&](const CompressedTrack& h, std::uint32_t& cursor) {
        if (h.format == CompressedTrack::rest || h.format == CompressedTrack::constant || h.frames < 2)
            return Key{0, 1.0f};
        if (h.first_time != last_first || h.frames != last_count) {
            last_key = locate(times + h.first_time, h.frames, t, cursor);
            last_first = h.first_time;
            last_count = h.frames;
        }
        cursor = last_key.k;
        return last_key;
    };
    for (std::size_t j = 0; j < n; j += 4) {
        const std::size_t lanes = std::min<std::size_t>(4, n - j);
        const std::uint32_t timed = lanes == 4 ? clip.groups()[j / 4] : CompressedClip::general_group;
        if (timed != CompressedClip::general_group) {
            const Key key = timed < clip.track_count() ? key_for(tracks[timed], keys[j / 4].cursor) : Key{0, 1.0f};
            sample_group<Wide>(clip, tracks + 3 * j, key, clip.full_groups()[j / 4] != 0, job.rest.data() + j, out + j,
                         keys[j / 4], segments[j / 4]);
            continue;
        }
        alignas(16) glm::quat r[4][2];
        float ta[4][3], tb[4][3], sa[4][3], sb[4][3];
        float st[4], sr[4], ss[4];
        for (std::size_t i = 0; i < lanes; ++i) {
            const CompressedTrack* h = tracks + 3 * (j + i);
            std::uint32_t* c = cursors + 3 * (j + i);
            const Transform& rest = job.rest[j + i];
            track_pair<3>(h[0], clip, times, key_for(h[0], c[0]), t, &rest.translation.x, ta[i], tb[i], st[i]);
            track_pair<4>(h[1], clip, times, key_for(h[1], c[1]), t, &rest.rotation.x, &r[i][0].x, &r[i][1].x, sr[i]);
            track_pair<3>(h[2], clip, times, key_for(h[2], c[2]), t, &rest.scale.x, sa[i], sb[i], ss[i]);
            const glm::vec3 t0(ta[i][0], ta[i][1], ta[i][2]), t1(tb[i][0], tb[i][1], tb[i][2]);
            const glm::vec3 s0(sa[i][0], sa[i][1], sa[i][2]), s1(sb[i][0], sb[i][1], sb[i][2]);
            out[j + i].translation = t0 + (t1 - t0) * st[i];
            out[j + i].scale = s0 + (s1 - s0) * ss[i];
        }
        if (lanes == 4) {
            const glm::quat* const q[4] = {r[0], r[1], r[2], r[3]};
            if (slerp4(q, sr, out + j)) continue;
        }
        for (std::size_t i = 0; i < lanes; ++i)
            out[j + i].rotation = sr[i] == 1.0f ? r[i][1] : slerp_shortest(r[i][0], r[i][1], sr[i]);
    }
}

#if SINEW_HAVE_AVX2
// AVX2 without FMA: the decode's variable shifts; the arithmetic stays one product and one sum
// per value, so the samples are the baseline's to the bit (what the builder measured).
SINEW_AVX2_NO_FMA void run_compressed_avx2(const SamplingJob& job, detail::DecodedKeys* keys,
                                           detail::DecodedSegment* segments) {
    run_compressed<true>(job, keys, segments);
}
#endif

}  // namespace

bool SamplingJob::run() const {
    if (!validate()) return false;
    if (compressed)
        SINEW_AVX2_OR(run_compressed_avx2(*this, context->keys_.data(), context->segments_.data()),
                      run_compressed<false>(*this, context->keys_.data(), context->segments_.data()));
    else
        run_job(*this);
    return true;
}

}  // namespace sinew::animation
