#pragma once
// Events from a float track: the edges where it crosses a threshold between two playback times.
#include <sinew/animation/float_track.hpp>
#include <sinew/animation/sampling.hpp>

#include <cstddef>
#include <span>

namespace sinew::animation {

// One threshold crossing. `time` is in the caller's playback timeline (the unwrapped times
// given to the job, so the third loop of a 1 s clip reports 2.x s). `rising` is in the
// direction of play: the value goes from <= threshold to > threshold as playback passes `time`.
struct TrackEdge {
    float time = 0.0f;
    bool rising = false;
};

// The edges of `track`, played over `duration` seconds (usually its clip's) with `wrap`,
// passed while playback moves from `from` to `to`:
//  - forward (from < to): edges at times in (from, to], in increasing time;
//  - backward (to < from): edges at times in [to, from), in decreasing time, rising and falling
//    swapped (what the value does as playback goes back).
// So consecutive calls that continue one another's times never report an edge twice, in either
// direction. Linear keys cross at the exact interpolated time; step keys at the key. Looping,
// the value also jumps at each wrap (from its value just before `duration` to its value at 0),
// and that edge is reported at the wrap. `edges` receives up to its size; `count` says how many
// were written and `truncated` whether more were passed. validate() refuses a missing or empty
// track, a duration or times that are not finite, and (looping) times more than 2^53 cycles
// from 0. No allocation, no throw.
struct TrackTriggeringJob {
    const FloatTrack* track = nullptr;
    float duration = 0.0f;
    Wrap wrap = Wrap::loop;
    float from = 0.0f;
    float to = 0.0f;
    float threshold = 0.5f;
    std::span<TrackEdge> edges;
    std::size_t* count = nullptr;
    bool* truncated = nullptr;  // optional

    bool validate() const;
    bool run() const;  // false (outputs untouched) when validate() fails
};

}  // namespace sinew::animation
