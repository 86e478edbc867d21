#include <sinew/animation/foot_placement.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/two_bone_ik.hpp>

#include "affine.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace sinew::animation {

const char* FootPlacementJob::problem() const {
    if (!skeleton) return "no skeleton";
    const std::size_t n = skeleton->size();
    if (locals.size() < n || models.size() < n) return "fewer locals or model matrices than joints";
    if (pelvis < 0 || std::size_t(pelvis) >= n) return "the pelvis is out of range";
    if (legs.size() > max_legs) return "more legs than FootPlacementJob::max_legs";
    for (const LegChain& leg : legs) {
        if (leg.hip < 0 || leg.knee < 0 || leg.ankle < 0 || std::size_t(leg.hip) >= n || std::size_t(leg.knee) >= n ||
            std::size_t(leg.ankle) >= n)
            return "a leg joint is out of range";
        if (leg.hip == pelvis || !is_ancestor(*skeleton, pelvis, leg.hip)) return "the pelvis is not an ancestor of a hip";
        if (leg.hip == leg.knee || !is_ancestor(*skeleton, leg.hip, leg.knee)) return "a hip is not an ancestor of its knee";
        if (leg.knee == leg.ankle || !is_ancestor(*skeleton, leg.knee, leg.ankle))
            return "a knee is not an ancestor of its ankle";
        if (!detail::finite(leg.knee_axis) || glm::dot(leg.knee_axis, leg.knee_axis) <= 1e-24f)
            return "a knee axis is zero or not finite";
        if (!std::isfinite(leg.ground)) return "a leg's ground height is not finite";
        if (!std::isfinite(leg.ground - reference_ground)) return "a leg's ground is too far from the reference ground";
    }
    if (!std::isfinite(reference_ground)) return "the reference ground is not finite";
    if (!detail::finite(pole) || glm::dot(pole, pole) <= 1e-24f) return "the pole vector is zero or not finite";
    if (!(weight >= 0.0f && weight <= 1.0f)) return "the weight is not in [0, 1]";
    return nullptr;
}

bool FootPlacementJob::run() const {
    if (!validate()) return false;
    std::array<glm::vec3, max_legs> targets;
    float lowest = 0.0f;
    for (std::size_t i = 0; i < legs.size(); ++i) {
        const float lift = (legs[i].ground - reference_ground) * weight;
        targets[i] = glm::vec3(models[std::size_t(legs[i].ankle)][3]) + glm::vec3(0.0f, lift, 0.0f);
        lowest = i == 0 ? lift : std::min(lowest, lift);
    }
    // The pelvis moves in model space; its local translation is in its parent's space.
    const auto p = std::size_t(pelvis);
    const std::int32_t parent = skeleton->parent(p);
    const glm::mat3 parent_basis = parent < 0 ? glm::mat3(1.0f) : glm::mat3(models[std::size_t(parent)]);
    locals[p].translation += glm::inverse(parent_basis) * glm::vec3(0.0f, lowest, 0.0f);
    LocalToModelJob{skeleton, locals, models, glm::mat4(1.0f), pelvis}.run();

    bool all = true;
    for (std::size_t i = 0; i < legs.size(); ++i) {
        const LegChain& leg = legs[i];
        glm::quat hip(1.0f, 0.0f, 0.0f, 0.0f), knee(1.0f, 0.0f, 0.0f, 0.0f);
        bool leg_reached = false;
        // The knee keeps the side the animation bends it to; `pole` only for a straight leg.
        const glm::vec3 h(models[std::size_t(leg.hip)][3]), k(models[std::size_t(leg.knee)][3]),
            a(models[std::size_t(leg.ankle)][3]);
        const glm::vec3 line = a - h;
        const float line2 = glm::dot(line, line);
        const glm::vec3 across = line2 > 0.0f ? (k - h) - line * (glm::dot(k - h, line) / line2) : glm::vec3(0.0f);
        const bool bent = glm::dot(across, across) > 1e-8f * glm::dot(k - h, k - h);
        TwoBoneIKJob ik{skeleton, models, leg.hip, leg.knee, leg.ankle, targets[i], bent ? across : pole, leg.knee_axis};
        ik.weight = weight;
        ik.start_correction = &hip;
        ik.middle_correction = &knee;
        ik.reached = &leg_reached;
        // A target the IK refuses (a pose that is not finite) leaves the leg as it is.
        if (!ik.run()) {
            all = false;
            continue;
        }
        all = all && leg_reached;
        apply_correction(locals[std::size_t(leg.hip)], hip);
        apply_correction(locals[std::size_t(leg.knee)], knee);
        LocalToModelJob{skeleton, locals, models, glm::mat4(1.0f), leg.hip}.run();
    }
    if (pelvis_offset) *pelvis_offset = lowest;
    if (reached) *reached = all;
    return true;
}

}  // namespace sinew::animation
