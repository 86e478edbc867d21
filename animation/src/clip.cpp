#include <sinew/animation/clip.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/animation/skeleton.hpp>

#include <algorithm>
#include <cmath>

namespace sinew::animation {

namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::quat& q) {
    return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

}  // namespace

Clip::Clip(std::string name, float duration_seconds, std::size_t joint_count)
    : name_(std::move(name)), duration_(duration_seconds), joint_count_(joint_count) {
    if (!std::isfinite(duration_seconds) || duration_seconds < 0.0f)
        throw Error("Clip '" + name_ + "': duration " + std::to_string(duration_seconds) +
                    " is not a finite number >= 0");
    if (joint_count > Skeleton::max_joints)
        throw Error("Clip '" + name_ + "': " + std::to_string(joint_count) + " joints, more than a skeleton holds (" +
                    std::to_string(Skeleton::max_joints) + ")");
    tracks_.resize(joint_count * 3);
}

void Clip::check(std::size_t joint, const char* what, std::span<const float> times,
                 std::size_t value_count, Interpolation interpolation) const {
    auto where = [&] { return "Clip '" + name_ + "': joint " + std::to_string(joint) + " " + what; };
    if (joint >= joint_count_)
        throw Error(where() + ": no such joint (the clip has " + std::to_string(joint_count_) + ")");
    std::size_t expected = times.size() * (interpolation == Interpolation::cubic ? 3 : 1);
    if (value_count != expected)
        throw Error(where() + ": " + std::to_string(value_count) + " values for " +
                    std::to_string(times.size()) + " keys");
    for (std::size_t k = 0; k < times.size(); ++k) {
        if (!std::isfinite(times[k]))
            throw Error(where() + ": key " + std::to_string(k) + " has a non-finite time");
        if (k && times[k] < times[k - 1])
            throw Error(where() + ": key " + std::to_string(k) + " time " + std::to_string(times[k]) +
                        " s comes before the previous key's " + std::to_string(times[k - 1]) + " s");
    }
}

std::uint32_t Clip::add_times(std::size_t joint, std::span<const float> times) {
    // Share the time array with a sibling track of the same joint, or a track of the joint
    // before, when identical: imported clips usually key every joint at the same times, and
    // the sampler then finds the key once for all joints that share it.
    for (std::size_t c = 0; c < 6; ++c) {
        if (c >= 3 && joint == 0) break;
        const TrackHeader& other = tracks_[c < 3 ? joint * 3 + c : (joint - 1) * 3 + (c - 3)];
        if (other.key_count == times.size() && other.key_count &&
            std::equal(times.begin(), times.end(), times_.begin() + other.first_time))
            return other.first_time;
    }
    auto first = std::uint32_t(times_.size());
    times_.insert(times_.end(), times.begin(), times.end());
    return first;
}

void Clip::set_translation(std::size_t joint, std::span<const float> times,
                           std::span<const glm::vec3> values, Interpolation interpolation) {
    check(joint, "translation", times, values.size(), interpolation);
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!finite(values[i]))
            throw Error("Clip '" + name_ + "': joint " + std::to_string(joint) +
                        " translation: value " + std::to_string(i) + " is not finite");
    TrackHeader h;
    h.key_count = std::uint32_t(times.size());
    h.interpolation = interpolation;
    h.first_time = add_times(joint, times);
    h.first_value = std::uint32_t(translations_.size());
    translations_.insert(translations_.end(), values.begin(), values.end());
    tracks_[joint * 3 + 0] = h;
}

void Clip::set_rotation(std::size_t joint, std::span<const float> times,
                        std::span<const glm::quat> values, Interpolation interpolation) {
    check(joint, "rotation", times, values.size(), interpolation);
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!finite(values[i]))
            throw Error("Clip '" + name_ + "': joint " + std::to_string(joint) + " rotation: value " +
                        std::to_string(i) + " is not finite");
    TrackHeader h;
    h.key_count = std::uint32_t(times.size());
    h.interpolation = interpolation;
    h.first_time = add_times(joint, times);
    h.first_value = std::uint32_t(rotations_.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        glm::quat q = values[i];
        bool tangent = interpolation == Interpolation::cubic && i % 3 != 1;
        if (!tangent) {
            float len = glm::length(q);
            if (len < 1e-12f)
                throw Error("Clip '" + name_ + "': joint " + std::to_string(joint) +
                            " rotation: value " + std::to_string(i) + " has zero length");
            // Kept bit for bit when already of unit length, so a clip written out
            // (animation::to_bytes) and read back is the same clip.
            if (std::abs(len - 1.0f) > 1e-6f) q = q / len;
        }
        rotations_.push_back(q);
    }
    tracks_[joint * 3 + 1] = h;
}

void Clip::set_scale(std::size_t joint, std::span<const float> times,
                     std::span<const glm::vec3> values, Interpolation interpolation) {
    check(joint, "scale", times, values.size(), interpolation);
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!finite(values[i]))
            throw Error("Clip '" + name_ + "': joint " + std::to_string(joint) + " scale: value " +
                        std::to_string(i) + " is not finite");
    TrackHeader h;
    h.key_count = std::uint32_t(times.size());
    h.interpolation = interpolation;
    h.first_time = add_times(joint, times);
    h.first_value = std::uint32_t(scales_.size());
    scales_.insert(scales_.end(), values.begin(), values.end());
    tracks_[joint * 3 + 2] = h;
}

namespace {
template <class V>
TrackView<V> view(const TrackHeader& h, const std::vector<float>& times, const std::vector<V>& values) {
    TrackView<V> v;
    v.interpolation = h.interpolation;
    if (!h.key_count) return v;
    v.times = std::span<const float>(times).subspan(h.first_time, h.key_count);
    v.values = std::span<const V>(values).subspan(
        h.first_value, h.key_count * (h.interpolation == Interpolation::cubic ? 3u : 1u));
    return v;
}
}  // namespace

const TrackHeader& Clip::header(std::size_t joint, int channel) const {
    if (joint >= joint_count_)
        throw Error("Clip '" + name_ + "': joint " + std::to_string(joint) + ": no such joint (the clip has " +
                    std::to_string(joint_count_) + ")");
    return tracks_[joint * 3 + std::size_t(channel)];
}

TrackView<glm::vec3> Clip::translation(std::size_t joint) const { return view(header(joint, 0), times_, translations_); }
TrackView<glm::quat> Clip::rotation(std::size_t joint) const { return view(header(joint, 1), times_, rotations_); }
TrackView<glm::vec3> Clip::scale(std::size_t joint) const { return view(header(joint, 2), times_, scales_); }

std::size_t Clip::key_count(Channel channel) const {
    std::size_t n = 0;
    for (std::size_t j = 0; j < joint_count_; ++j) n += tracks_[j * 3 + std::size_t(channel)].key_count;
    return n;
}

std::size_t Clip::key_bytes() const {
    return times_.size() * sizeof(float) + translations_.size() * sizeof(glm::vec3) +
           rotations_.size() * sizeof(glm::quat) + scales_.size() * sizeof(glm::vec3);
}

}  // namespace sinew::animation

namespace sinew::animation {

void Clip::add_float_track(FloatTrack track) {
    if (track.name().empty()) throw Error("Clip '" + name_ + "': a float track needs a name");
    if (find_float_track(track.name()))
        throw Error("Clip '" + name_ + "': there is already a float track named '" + track.name() + "'");
    float_tracks_.push_back(std::move(track));
}

const FloatTrack* Clip::find_float_track(std::string_view name) const {
    for (const FloatTrack& t : float_tracks_)
        if (t.name() == name) return &t;
    return nullptr;
}

}  // namespace sinew::animation
