#include <sinew/animation/track_triggering.hpp>

#include "affine.hpp"

#include <algorithm>
#include <cmath>

namespace sinew::animation {

namespace {

// One cycle [0, duration] of a track as a polyline of points: (0, value at 0+), the keys
// strictly inside, (duration, value just before it); looping adds (duration, value at 0+), the
// jump at the wrap. Step keys hold a point's value until the next point's time.
struct Cycle {
    const float* times = nullptr;
    const float* values = nullptr;
    std::size_t first = 0, inside = 0;  // keys [first, first + inside) lie inside the cycle
    double duration = 0.0;
    bool step = false;
    bool loop = false;
    float start = 0.0f, end = 0.0f;

    std::size_t points() const { return inside + (loop ? 3 : 2); }
    double time(std::size_t i) const {
        if (i == 0) return 0.0;
        if (i <= inside) return double(times[first + i - 1]);
        return duration;
    }
    float value(std::size_t i) const {
        if (i == 0) return start;
        if (i <= inside) return values[first + i - 1];
        return i == inside + 1 ? end : start;
    }
};

Cycle describe(const FloatTrack& track, double duration, bool loop) {
    Cycle c;
    c.times = track.times().data();
    c.values = track.values().data();
    c.duration = duration;
    c.step = track.interpolation() == Interpolation::step;
    c.loop = loop;
    const std::size_t n = track.size();
    const float d = float(duration);
    const float* begin = c.times;
    const float* end = c.times + n;
    c.first = std::size_t(std::upper_bound(begin, end, 0.0f) - begin);
    // Looping, time `duration` is time 0 again: a key exactly there is never reached.
    const std::size_t last = std::size_t((loop ? std::lower_bound(begin, end, d) : std::upper_bound(begin, end, d)) - begin);
    c.inside = last > c.first ? last - c.first : 0;
    c.start = track.sample(0.0f);
    if (!loop) {
        c.end = track.sample(d);
    } else {
        // The value just before `duration`: what the key before it holds or interpolates to.
        const std::size_t j = std::size_t(std::lower_bound(begin, end, d) - begin);
        if (j == 0)
            c.end = c.values[0];
        else if (c.step || j == n)
            c.end = c.values[j - 1];
        else {
            const float dt = c.times[j] - c.times[j - 1];
            const float s = dt > 0.0f ? (d - c.times[j - 1]) / dt : 1.0f;
            c.end = c.values[j - 1] + (c.values[j] - c.values[j - 1]) * s;
        }
    }
    return c;
}

// Where segment i (point i to point i + 1) crosses the threshold, or false.
bool crossing(const Cycle& c, std::size_t i, float threshold, double& t) {
    const float va = c.value(i), vb = c.value(i + 1);
    if ((va > threshold) == (vb > threshold)) return false;
    const double a = c.time(i), b = c.time(i + 1);
    if (c.step || !(b > a)) {
        t = b;
        return true;
    }
    const double s = (double(threshold) - double(va)) / (double(vb) - double(va));
    t = std::clamp(a + s * (b - a), a, b);
    return true;
}

}  // namespace

bool TrackTriggeringJob::validate() const {
    if (!(track && track->size() && count && std::isfinite(duration) && duration >= 0.0f && std::isfinite(from) &&
          std::isfinite(to) && std::isfinite(threshold)))
        return false;
    // Looping, the cycle counts are integers.
    const double d = duration;
    return wrap != Wrap::loop || !(d > 0.0) || (detail::loops_fit(from, d) && detail::loops_fit(to, d));
}

bool TrackTriggeringJob::run() const {
    if (!validate()) return false;
    std::size_t written = 0;
    bool more = false;
    auto emit = [&](double time, bool rising) {
        if (written < edges.size())
            edges[written++] = {float(time), rising};
        else
            more = true;
        return !more;
    };
    if (from != to && duration > 0.0f) {
        const bool loop = wrap == Wrap::loop;
        const double d = duration;
        const Cycle c = describe(*track, d, loop);
        const std::size_t segments = c.points() - 1;
        const bool forward = to > from;
        const double f = from, t_end = to;
        // A track that never crosses in a cycle crosses in none: skip the cycle walk.
        bool any = false;
        for (std::size_t i = 0; i < segments && !any; ++i) {
            double t;
            any = crossing(c, i, threshold, t);
        }
        if (any) {
            std::int64_t k0 = 0, k1 = 0;
            if (loop) {
                k0 = std::int64_t(std::floor(f / d));
                k1 = std::int64_t(std::floor(t_end / d));
            }
            if (forward) {
                for (std::int64_t k = k0; k <= k1 && !more; ++k) {
                    const double base = loop ? double(k) * d : 0.0;
                    const double lo = f - base, hi = t_end - base;
                    for (std::size_t i = 0; i < segments; ++i) {
                        double t;
                        if (!crossing(c, i, threshold, t)) continue;
                        if (t > hi) break;
                        if (t > lo && !emit(base + t, c.value(i + 1) > threshold)) break;
                    }
                }
            } else {
                for (std::int64_t k = k0; k >= k1 && !more; --k) {
                    const double base = loop ? double(k) * d : 0.0;
                    const double lo = t_end - base, hi = f - base;
                    for (std::size_t i = segments; i-- > 0;) {
                        double t;
                        if (!crossing(c, i, threshold, t)) continue;
                        if (t < lo) break;
                        // Backward, the value goes from point i + 1 to point i.
                        if (t < hi && !emit(base + t, c.value(i) > threshold)) break;
                    }
                }
            }
        }
    }
    *count = written;
    if (truncated) *truncated = more;
    return true;
}

}  // namespace sinew::animation
