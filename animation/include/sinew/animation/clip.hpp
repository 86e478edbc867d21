#pragma once
// An animation clip: per joint a translation, a rotation and a scale track, times in seconds.
//
// Memory layout (chosen for the sampler): all key times of all tracks live in one float array,
// values in one array per kind (vec3 translations, quat rotations, vec3 scales); a track is a
// 16-byte header {first time, first value, key count, interpolation}. Tracks of one joint, or
// of a joint and the one before it, whose times are identical share one time array, which is
// the usual case for imported files. A linear key costs 12 (vec3) or 16 (quat) bytes of value
// plus 4 bytes of time, or 4/3 bytes of time when T, R and S share their times: 14.67 bytes per
// key on average in that case, 13.33 plus a little when every joint shares them, 17.33 when
// nothing is shared. Cubic keys store in-tangent, value, out-tangent (3x the value bytes).
#include <sinew/animation/float_track.hpp>
#include <sinew/animation/interpolation.hpp>
#include <sinew/animation/transform.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sinew::animation {

enum class Channel : std::uint8_t { translation = 0, rotation = 1, scale = 2 };

struct TrackHeader {
    std::uint32_t first_time = 0;
    std::uint32_t first_value = 0;
    std::uint32_t key_count = 0;  // 0: the joint keeps its rest value for this channel
    Interpolation interpolation = Interpolation::linear;
};

template <class Value>
struct TrackView {
    std::span<const float> times;    // seconds, non-decreasing, all finite
    std::span<const Value> values;   // key_count values, or 3 * key_count for cubic (in, v, out)
    Interpolation interpolation = Interpolation::linear;
    std::size_t size() const { return times.size(); }
};

class Clip {
public:
    Clip() = default;
    // duration < 0 or non-finite, or more joints than Skeleton::max_joints, throws
    // sinew::Error. A clip of zero duration is one pose.
    Clip(std::string name, float duration_seconds, std::size_t joint_count);

    const std::string& name() const { return name_; }
    float duration() const { return duration_; }
    std::size_t joint_count() const { return joint_count_; }

    // Offline building (allocates). Times in seconds must be finite and non-decreasing, values
    // finite, values.size() == times.size() (x3 for cubic); anything else throws sinew::Error
    // naming the clip, the joint index and the key. Rotations are normalised.
    void set_translation(std::size_t joint, std::span<const float> times,
                         std::span<const glm::vec3> values, Interpolation = Interpolation::linear);
    void set_rotation(std::size_t joint, std::span<const float> times,
                      std::span<const glm::quat> values, Interpolation = Interpolation::linear);
    void set_scale(std::size_t joint, std::span<const float> times,
                   std::span<const glm::vec3> values, Interpolation = Interpolation::linear);

    // A joint outside the clip throws sinew::Error.
    TrackView<glm::vec3> translation(std::size_t joint) const;
    TrackView<glm::quat> rotation(std::size_t joint) const;
    TrackView<glm::vec3> scale(std::size_t joint) const;

    // Number of keys of one kind summed over all joints.
    std::size_t key_count(Channel channel) const;
    std::size_t track_count() const { return tracks_.size(); }
    // Bytes held by keys (times + values), and by track headers.
    std::size_t key_bytes() const;
    std::size_t header_bytes() const { return tracks_.size() * sizeof(TrackHeader); }

    // Float tracks (events, curves), in the order added. add_float_track throws sinew::Error
    // naming the clip when the name is empty or already taken (the track checks its keys).
    void add_float_track(FloatTrack track);
    std::span<const FloatTrack> float_tracks() const { return float_tracks_; }
    // The track with that name, or nullptr.
    const FloatTrack* find_float_track(std::string_view name) const;

    // Raw access for the sampler: tracks are joint-major, 3 per joint (T, R, S).
    std::span<const TrackHeader> tracks() const { return tracks_; }
    std::span<const float> times() const { return times_; }
    std::span<const glm::vec3> translations() const { return translations_; }
    std::span<const glm::quat> rotations() const { return rotations_; }
    std::span<const glm::vec3> scales() const { return scales_; }

private:
    std::uint32_t add_times(std::size_t joint, std::span<const float> times);
    const TrackHeader& header(std::size_t joint, int channel) const;  // throws for a joint outside
    void check(std::size_t joint, const char* what, std::span<const float> times,
               std::size_t value_count, Interpolation interpolation) const;

    std::string name_;
    float duration_ = 0.0f;
    std::size_t joint_count_ = 0;
    std::vector<TrackHeader> tracks_;
    std::vector<float> times_;
    std::vector<glm::vec3> translations_;
    std::vector<glm::quat> rotations_;
    std::vector<glm::vec3> scales_;
    std::vector<FloatTrack> float_tracks_;
};

}  // namespace sinew::animation
