#include <sinew/animation/sampling.hpp>
#include <sinew/animation/two_bone_ik.hpp>

#include "affine.hpp"

#include <algorithm>
#include <cmath>

namespace sinew::animation {

bool is_ancestor(const Skeleton& skeleton, std::int32_t ancestor, std::int32_t joint) {
    if (ancestor < 0 || joint < 0 || std::size_t(joint) >= skeleton.size()) return false;
    while (joint > ancestor) joint = skeleton.parent(std::size_t(joint));
    return joint == ancestor;
}

void apply_correction(Transform& local, const glm::quat& correction) {
    local.rotation = glm::normalize(local.rotation * correction);
}

namespace {

bool usable_direction(const glm::vec3& v) { return detail::finite(v) && glm::dot(v, v) > 1e-24f; }

glm::quat scaled(const glm::quat& correction, float weight) {
    if (weight >= 1.0f) return correction;
    if (weight <= 0.0f) return glm::quat(1, 0, 0, 0);
    return glm::normalize(slerp_shortest(glm::quat(1, 0, 0, 0), correction, weight));
}

// The turn about unit `axis` that takes the part of `from` across the axis onto the part of
// `to` across it; none when either part vanishes.
glm::quat turn_about(const glm::vec3& axis, const glm::vec3& from, const glm::vec3& to, float tiny) {
    const glm::vec3 a = from - axis * glm::dot(from, axis), b = to - axis * glm::dot(to, axis);
    const float la = glm::length(a), lb = glm::length(b);
    if (!(la > tiny) || !(lb > tiny)) return glm::quat(1, 0, 0, 0);
    const float angle = std::atan2(glm::dot(glm::cross(a, b), axis) / (la * lb), glm::dot(a, b) / (la * lb));
    return glm::angleAxis(angle, axis);
}

}  // namespace

const char* TwoBoneIKJob::problem() const {
    if (!skeleton) return "no skeleton";
    const auto n = std::int32_t(skeleton->size());
    if (models.size() < skeleton->size()) return "fewer model matrices than joints";
    if (start < 0 || start >= n || middle < 0 || middle >= n || end < 0 || end >= n) return "a joint is out of range";
    if (start == middle || !is_ancestor(*skeleton, start, middle)) return "the start joint is not an ancestor of the middle joint";
    if (middle == end || !is_ancestor(*skeleton, middle, end)) return "the middle joint is not an ancestor of the end joint";
    if (!detail::finite(target)) return "the target is not finite";
    if (!usable_direction(pole)) return "the pole vector is zero or not finite";
    if (!usable_direction(middle_axis)) return "the middle joint's axis is zero or not finite";
    if (!std::isfinite(twist)) return "the twist is not finite";
    if (!(soften > 0.0f && soften <= 1.0f)) return "soften is not in (0, 1]";
    if (!(weight >= 0.0f && weight <= 1.0f)) return "the weight is not in [0, 1]";
    if (!start_correction || !middle_correction) return "no output for the corrections";
    return nullptr;
}

bool TwoBoneIKJob::run() const {
    if (!validate()) return false;
    const glm::mat4& ms = models[std::size_t(start)];
    const glm::mat4& mm = models[std::size_t(middle)];
    const glm::mat4& me = models[std::size_t(end)];
    const glm::vec3 s(ms[3]), m(mm[3]), e(me[3]);
    const glm::quat rs = detail::rotation_of(ms), rm = detail::rotation_of(mm);
    const glm::vec3 u = s - m, v = e - m;
    const float a = glm::length(u), b = glm::length(v), chain = a + b;
    // Lengths below this are taken as zero: far under float precision of the chain itself.
    const float tiny = 1e-6f * std::max(chain, 1e-30f);
    const glm::vec3 to_target = target - s;
    const float distance = glm::length(to_target);

    // 1. The middle joint: the start-to-end distance the target asks for.
    glm::quat middle_turn(1, 0, 0, 0);
    if (a > tiny && b > tiny) {
        float want = distance;
        if (soften < 1.0f) {
            const float knee = soften * chain, rest = chain - knee;
            if (want > knee && rest > 0.0f) want = knee + rest * (1.0f - std::exp(-(want - knee) / rest));
        }
        want = std::clamp(want, std::abs(a - b), chain);
        const glm::vec3 axis = glm::normalize(rm * middle_axis);
        // dot(u, turn(phi) v) = A + B cos(phi) + C sin(phi) must be (a^2 + b^2 - want^2) / 2.
        const glm::vec3 along = axis * glm::dot(v, axis), across = v - along;
        const float A = glm::dot(u, along), B = glm::dot(u, across), C = glm::dot(u, glm::cross(axis, across));
        const float radius = std::sqrt(B * B + C * C);
        if (radius > tiny * tiny) {
            const float c = 0.5f * (a * a + b * b - want * want);
            const float alpha = std::atan2(C, B);
            const float delta = std::acos(std::clamp((c - A) / radius, -1.0f, 1.0f));
            auto wrap = [](float x) { return std::remainder(x, 2.0f * 3.14159265358979f); };
            const float phi1 = wrap(alpha + delta), phi2 = wrap(alpha - delta);
            auto side = [&](float phi) { return glm::dot(glm::cross(u, glm::angleAxis(phi, axis) * v), axis); };
            const float s1 = side(phi1), s2 = side(phi2);
            float phi;
            if (std::abs(s1 - s2) > 1e-6f * a * b)
                phi = s1 < s2 ? phi1 : phi2;  // bent the way the axis bends it
            else
                phi = std::abs(phi1) <= std::abs(phi2) ? phi1 : phi2;
            middle_turn = glm::angleAxis(phi, axis);
        }
    }
    const glm::vec3 end_bent = m + middle_turn * v;

    // 2. The start joint: swing the chain onto the target line, then roll it to the pole.
    glm::quat start_turn(1, 0, 0, 0);
    const glm::vec3 reach = end_bent - s;
    const float reach_length = glm::length(reach);
    if (distance > tiny) {
        const glm::vec3 line = to_target / distance;
        if (reach_length > tiny) start_turn = detail::from_to(reach / reach_length, line);
        const glm::vec3 knee = start_turn * (m - s);
        start_turn = turn_about(line, knee, pole, tiny) * start_turn;
        if (twist != 0.0f) start_turn = glm::angleAxis(twist, line) * start_turn;
    }

    if (reached) {
        const glm::vec3 final_end = s + start_turn * reach;
        *reached = glm::length(final_end - target) <= 1e-4f * std::max(chain, 1e-30f);
    }
    // Model-space turns about each joint become local ones: R^-1 * turn * R.
    *start_correction = scaled(glm::normalize(glm::inverse(rs) * start_turn * rs), weight);
    *middle_correction = scaled(glm::normalize(glm::inverse(rm) * middle_turn * rm), weight);
    return true;
}

}  // namespace sinew::animation
