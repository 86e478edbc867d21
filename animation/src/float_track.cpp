#include <sinew/animation/error.hpp>
#include <sinew/animation/float_track.hpp>

#include <algorithm>
#include <cmath>

namespace sinew::animation {

FloatTrack::FloatTrack(std::string name, std::vector<float> times, std::vector<float> values,
                       Interpolation interpolation)
    : name_(std::move(name)), times_(std::move(times)), values_(std::move(values)), interpolation_(interpolation) {
    auto where = [&] { return "float track '" + name_ + "'"; };
    if (interpolation == Interpolation::cubic) throw Error(where() + ": cubic keys are not supported (step or linear)");
    if (times_.empty()) throw Error(where() + ": no keys");
    if (times_.size() != values_.size())
        throw Error(where() + ": " + std::to_string(values_.size()) + " values for " + std::to_string(times_.size()) +
                    " keys");
    for (std::size_t k = 0; k < times_.size(); ++k) {
        if (!std::isfinite(times_[k])) throw Error(where() + ": key " + std::to_string(k) + " has a non-finite time");
        if (!std::isfinite(values_[k])) throw Error(where() + ": key " + std::to_string(k) + " has a non-finite value");
        if (k && times_[k] < times_[k - 1])
            throw Error(where() + ": key " + std::to_string(k) + " time " + std::to_string(times_[k]) +
                        " s comes before the previous key's " + std::to_string(times_[k - 1]) + " s");
    }
}

float FloatTrack::sample(float t) const {
    const std::size_t n = times_.size();
    if (n == 0) return 0.0f;
    if (!(t >= times_[0])) return values_[0];
    // The first key after t: the value is held from (or interpolated out of) the one before it,
    // so of several keys at one time the last wins.
    const auto after = std::size_t(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
    if (after == n) return values_[n - 1];
    const std::size_t k = after - 1;
    if (interpolation_ == Interpolation::step) return values_[k];
    const float dt = times_[after] - times_[k];
    const float s = dt > 0.0f ? (t - times_[k]) / dt : 1.0f;
    return values_[k] + (values_[after] - values_[k]) * s;
}

}  // namespace sinew::animation
