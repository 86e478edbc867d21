#pragma once
// A named float track of a clip: a foot's contact, a weight, a curve for the game. The
// triggering job (track_triggering.hpp) turns it into events.
#include <sinew/animation/interpolation.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace sinew::animation {

// Keys are step (the value of the last key at or before t) or linear; clamped at both ends.
class FloatTrack {
public:
    FloatTrack() = default;
    // Throws sinew::Error naming the track and the key for unsorted or non-finite times,
    // non-finite values, a count mismatch, no keys, or cubic interpolation.
    FloatTrack(std::string name, std::vector<float> times, std::vector<float> values,
               Interpolation interpolation = Interpolation::linear);

    const std::string& name() const { return name_; }
    std::span<const float> times() const { return times_; }
    std::span<const float> values() const { return values_; }
    Interpolation interpolation() const { return interpolation_; }
    std::size_t size() const { return times_.size(); }

    // Value at `seconds` (track time, not wrapped). No allocation.
    float sample(float seconds) const;

private:
    std::string name_;
    std::vector<float> times_, values_;
    Interpolation interpolation_ = Interpolation::linear;
};

}  // namespace sinew::animation
