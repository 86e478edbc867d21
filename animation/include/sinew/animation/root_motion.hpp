#pragma once
// Root motion: a clip's travel (translation and turn of a chosen joint) moved out of the clip
// into a motion track once, offline; at run time, the motion between two playback times,
// which the game applies to the character's world transform.
#include <sinew/animation/clip.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/skeleton.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sinew::animation {

// A rigid motion on the ground: turn by `yaw` radians about +Y, then move by `translation`
// (apply as world = world * to_matrix(motion)). Composition and inverse are exact.
struct Motion {
    glm::vec3 translation{0.0f};
    float yaw = 0.0f;
};

Motion compose(const Motion& a, const Motion& b);  // a then b, b in a's frame
Motion inverse(const Motion& m);
glm::mat4 to_matrix(const Motion& m);

// Motion over time from the start of one cycle of a clip: motion(0) is no motion, motion(d)
// is what one loop adds. Keys are linear in translation and in (unwrapped) yaw.
class MotionTrack {
public:
    MotionTrack() = default;
    // Times finite, non-decreasing, from 0 to `duration`; values finite; the first key no
    // motion (it is subtracted otherwise). `joint` is the joint the motion was taken from (-1:
    // the skeleton's root); a masked layer's share of the motion is its mask there. Throws
    // sinew::Error naming the track and the key.
    MotionTrack(std::string name, float duration, std::vector<float> times, std::vector<glm::vec3> translations,
                std::vector<float> yaws, std::int32_t joint = -1);

    const std::string& name() const { return name_; }
    std::int32_t joint() const { return joint_; }
    float duration() const { return duration_; }
    std::span<const float> times() const { return times_; }
    std::span<const glm::vec3> translations() const { return translations_; }
    std::span<const float> yaws() const { return yaws_; }

    // Within one cycle, t clamped to [0, duration]. No allocation.
    Motion sample(float seconds) const;
    // Since playback time 0, with loops accumulated (looping: cycle^k then the rest of the
    // cycle, k = floor(t / duration), negative for negative times; clamp: sample(clamp(t))).
    // A time that is not finite, or (looping) more than 2^53 loops from 0, gives sample(0).
    Motion at(double seconds, Wrap wrap = Wrap::loop) const;
    // What one full loop adds.
    Motion cycle() const { return sample(duration_); }

private:
    std::string name_;
    float duration_ = 0.0f;
    std::vector<float> times_;
    std::vector<glm::vec3> translations_;
    std::vector<float> yaws_;
    std::int32_t joint_ = -1;
};

// What to extract. Model space, +Y up; by default the horizontal translation and the yaw.
struct MotionExtraction {
    std::int32_t joint = -1;  // the root joint whose motion is taken out (e.g. the hips)
    bool x = true, y = false, z = true, yaw = true;
};

// Offline, once per clip (allocates): samples the joint's model-space transform at its keys
// (translation and rotation keys, plus 0 and the duration), makes the motion track of the
// selected components relative to time 0, and rewrites the joint's translation and rotation
// tracks (linear, at those times) so that to_matrix(track.sample(t)) * model'(t) = model(t):
// the rest of the joint's motion (bob, sway, tilt) stays in the clip, and time 0 is unchanged.
// Throws sinew::Error naming the clip for a joint that does not exist, a clip for another
// skeleton, or nothing selected.
MotionTrack extract_root_motion(Clip& clip, const Skeleton& skeleton, const MotionExtraction& settings);
// Same, naming the joint.
MotionTrack extract_root_motion(Clip& clip, const Skeleton& skeleton, std::string_view joint,
                                MotionExtraction settings = {});

// The motion from playback time `from` to `to` (either direction, across any number of
// loops): at(from)^-1 * at(to), in the character's frame at `from`. validate() refuses times
// that are not finite or (looping) more than 2^53 loops from 0. No allocation, no throw.
struct RootMotionJob {
    const MotionTrack* track = nullptr;
    double from = 0.0;
    double to = 0.0;
    Wrap wrap = Wrap::loop;
    Motion* output = nullptr;

    bool validate() const;
    bool run() const;
};

// Blends the deltas of the clips mixed into one pose with the weights they were mixed with
// (cross-fade, layers): the normalised weighted average of translations and yaws. A total
// weight below `threshold` gives no motion. No allocation, no throw.
struct MotionBlendJob {
    std::span<const Motion> motions;
    std::span<const float> weights;
    Motion* output = nullptr;
    float threshold = 1e-4f;

    bool validate() const;
    bool run() const;
};

}  // namespace sinew::animation
