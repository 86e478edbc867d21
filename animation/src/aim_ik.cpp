#include <sinew/animation/aim_ik.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/two_bone_ik.hpp>

#include "affine.hpp"

#include <algorithm>
#include <cmath>

namespace sinew::animation {

namespace {

bool usable_direction(const glm::vec3& v) { return detail::finite(v) && glm::dot(v, v) > 1e-24f; }

const char* vector_problem(const glm::vec3& target, const glm::vec3& forward, const glm::vec3& offset,
                           const glm::vec3& up, const glm::vec3& pole, float twist) {
    if (!detail::finite(target)) return "the target is not finite";
    if (!usable_direction(forward)) return "the forward axis is zero or not finite";
    if (!detail::finite(offset)) return "the offset is not finite";
    if (!usable_direction(up)) return "the up axis is zero or not finite";
    if (!usable_direction(pole)) return "the pole vector is zero or not finite";
    if (!std::isfinite(twist)) return "the twist is not finite";
    return nullptr;
}

}  // namespace

const char* AimIKJob::problem() const {
    for (int c = 0; c < 4; ++c)
        if (!std::isfinite(joint[c].x) || !std::isfinite(joint[c].y) || !std::isfinite(joint[c].z) ||
            !std::isfinite(joint[c].w))
            return "the joint matrix is not finite";
    if (const char* p = vector_problem(target, forward, offset, up, pole, twist)) return p;
    if (!(weight >= 0.0f && weight <= 1.0f)) return "the weight is not in [0, 1]";
    if (!correction) return "no output for the correction";
    return nullptr;
}

bool AimIKJob::run() const {
    if (!validate()) return false;
    const glm::vec3 pivot(joint[3]);
    const glm::quat r = detail::rotation_of(joint);
    const glm::vec3 f = glm::normalize(r * forward);
    const glm::vec3 o = glm::mat3(joint) * offset;  // the eyes, from the pivot, in model space
    const glm::vec3 to_target = target - pivot;
    const float distance = glm::length(to_target);
    const float tiny = 1e-6f * std::max({distance, glm::length(o), 1e-30f});

    glm::quat turn(1, 0, 0, 0);
    bool reachable = false;
    if (distance > tiny) {
        // The ray o + k f passes through the target when the vector from the pivot to the ray's
        // point at the target's distance, o_across + k f (k >= 0), turns onto the target.
        const glm::vec3 across = o - f * glm::dot(o, f);
        const float h2 = glm::dot(across, across), d2 = distance * distance;
        reachable = d2 > h2;
        glm::vec3 aim = across + f * (reachable ? std::sqrt(d2 - h2) : 0.0f);
        if (glm::dot(aim, aim) <= tiny * tiny) aim = f;
        const glm::vec3 line = to_target / distance;
        turn = detail::from_to(glm::normalize(aim), line);
        // Roll about the line to the target: the ray keeps passing through it.
        const glm::vec3 turned_up = turn * (r * up);
        const glm::vec3 up_across = turned_up - line * glm::dot(turned_up, line);
        const glm::vec3 pole_across = pole - line * glm::dot(pole, line);
        const float lu = glm::length(up_across), lp = glm::length(pole_across);
        if (lu > 1e-6f * glm::length(turned_up) && lp > 1e-6f * glm::length(pole)) {
            const float angle = std::atan2(glm::dot(glm::cross(up_across, pole_across), line) / (lu * lp),
                                           glm::dot(up_across, pole_across) / (lu * lp));
            turn = glm::angleAxis(angle, line) * turn;
        }
        if (twist != 0.0f) turn = glm::angleAxis(twist, line) * turn;
    }
    if (reached) {
        bool hit = false;
        if (reachable) {
            const glm::vec3 ray = turn * f, eyes = pivot + turn * o;
            const glm::vec3 look = target - eyes;
            const float angle = std::atan2(glm::length(glm::cross(ray, look)), glm::dot(ray, look));
            hit = angle <= 1e-4f;
        }
        *reached = hit;
    }
    glm::quat local = distance > tiny ? glm::normalize(glm::inverse(r) * turn * r) : glm::quat(1, 0, 0, 0);
    if (weight <= 0.0f)
        local = glm::quat(1, 0, 0, 0);
    else if (weight < 1.0f)
        local = glm::normalize(slerp_shortest(glm::quat(1, 0, 0, 0), local, weight));
    *correction = local;
    return true;
}

const char* AimChainJob::problem() const {
    if (!skeleton) return "no skeleton";
    const std::size_t n = skeleton->size();
    if (locals.size() < n || models.size() < n) return "fewer locals or model matrices than joints";
    if (joints.empty()) return "an empty chain";
    if (weights.size() != joints.size()) return "not one weight per chain joint";
    for (std::size_t i = 0; i < joints.size(); ++i) {
        if (joints[i] < 0 || std::size_t(joints[i]) >= n) return "a chain joint is out of range";
        if (i && (joints[i] == joints[i - 1] || !is_ancestor(*skeleton, joints[i - 1], joints[i])))
            return "a chain joint is not an ancestor of the next";
        if (!(weights[i] >= 0.0f && weights[i] <= 1.0f)) return "a chain weight is not in [0, 1]";
        // Each joint's aim inverts its model matrix (the turns before it keep its scale, so
        // checking them here means run() never stops halfway).
        const glm::mat4& m = models[std::size_t(joints[i])];
        const float det = glm::determinant(glm::mat3(m));
        if (!(std::abs(det) > 0.0f) || !std::isfinite(det) || !detail::finite(glm::vec3(m[3])))
            return "a chain joint's model matrix is not finite or not invertible";
    }
    return vector_problem(target, forward, offset, up, pole, twist);
}

bool AimChainJob::run() const {
    if (!validate()) return false;
    const auto tip = std::size_t(joints.back());
    bool hit = false;
    for (std::size_t i = 0; i < joints.size(); ++i) {
        const auto j = std::size_t(joints[i]);
        const glm::mat4& joint = models[j];
        const glm::mat4& last = models[tip];
        // The last joint's eyes, axes and up seen from this joint.
        const glm::quat to_local = glm::inverse(detail::rotation_of(joint)) * detail::rotation_of(last);
        const glm::vec3 eyes = glm::vec3(detail::affine_inverse(joint) * (last * glm::vec4(offset, 1.0f)));
        glm::quat correction;
        bool reached_here = false;
        AimIKJob aim{joint, target, to_local * forward, eyes, to_local * up, pole, i + 1 == joints.size() ? twist : 0.0f,
                     weights[i], &correction, &reached_here};
        if (!aim.run()) return false;
        hit = reached_here && weights[i] >= 1.0f;
        apply_correction(locals[j], correction);
        LocalToModelJob{skeleton, locals, models, glm::mat4(1.0f), joints[i], joints.back()}.run();
    }
    LocalToModelJob{skeleton, locals, models, glm::mat4(1.0f), joints.front()}.run();
    if (reached) *reached = hit;
    return true;
}

}  // namespace sinew::animation
