#pragma once
// Shared by the motion tests (issue 14): a posed skeleton and two-bone / aim helpers that apply
// the jobs' corrections the way a game does.
#include <sinew/animation/aim_ik.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/model.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/two_bone_ik.hpp>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace motion_test {

using namespace sinew::animation;

struct Posed {
    const Skeleton* skeleton = nullptr;
    std::vector<Transform> locals;
    std::vector<glm::mat4> models;

    glm::vec3 position(std::int32_t j) const { return glm::vec3(models[std::size_t(j)][3]); }
    void update() { LocalToModelJob{skeleton, locals, models}.run(); }
};

inline Posed pose(const Model& model, int clip, float seconds) {
    Posed p;
    p.skeleton = &model.skeleton;
    p.locals.assign(model.skeleton.rest().begin(), model.skeleton.rest().end());
    p.models.resize(model.skeleton.size());
    if (clip >= 0) {
        const Clip& c = model.clips[std::size_t(clip)];
        SamplingContext context(c);
        SamplingJob{&c, seconds, Wrap::loop, &context, model.skeleton.rest(), p.locals}.run();
    }
    p.update();
    return p;
}

inline glm::quat model_rotation(const glm::mat4& m) {
    glm::mat3 r(m);
    for (int c = 0; c < 3; ++c) r[c] = glm::normalize(r[c]);
    return glm::normalize(glm::quat_cast(r));
}

// The hinge a chain bends about in this pose, in the middle joint's local space; for a straight
// chain, an axis across it.
inline glm::vec3 bend_axis(const Posed& p, std::int32_t start, std::int32_t middle, std::int32_t end) {
    const glm::vec3 s = p.position(start), m = p.position(middle), e = p.position(end);
    glm::vec3 n = glm::cross(e - m, s - m);
    if (glm::length(n) < 1e-4f * glm::length(e - m) * glm::length(s - m)) {
        const glm::vec3 line = glm::normalize(e - s);
        n = glm::cross(line, std::abs(line.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
    }
    return glm::inverse(model_rotation(p.models[std::size_t(middle)])) * glm::normalize(n);
}

// Which way the chain bends about the middle joint's hinge: negative when a positive turn about
// the hinge made the bend (the side the two-bone job must keep), positive when folded backwards.
inline float hinge_side(const Posed& p, std::int32_t start, std::int32_t middle, std::int32_t end, glm::vec3 axis) {
    const glm::vec3 s = p.position(start), m = p.position(middle), e = p.position(end);
    const glm::vec3 n = model_rotation(p.models[std::size_t(middle)]) * glm::normalize(axis);
    return glm::dot(glm::cross(s - m, e - m), n) / (glm::length(s - m) * glm::length(e - m));
}

struct TwoBoneResult {
    bool reached = false;
    glm::quat start_correction, middle_correction;
};

inline TwoBoneResult solve(Posed& p, std::int32_t start, std::int32_t middle, std::int32_t end, glm::vec3 target,
                           glm::vec3 pole, glm::vec3 axis, float weight = 1.0f, float twist = 0.0f, float soften = 1.0f) {
    TwoBoneResult r;
    TwoBoneIKJob job;
    job.skeleton = p.skeleton;
    job.models = p.models;
    job.start = start;
    job.middle = middle;
    job.end = end;
    job.target = target;
    job.pole = pole;
    job.middle_axis = axis;
    job.twist = twist;
    job.soften = soften;
    job.weight = weight;
    job.start_correction = &r.start_correction;
    job.middle_correction = &r.middle_correction;
    job.reached = &r.reached;
    if (!job.run()) throw std::runtime_error(job.problem() ? job.problem() : "two-bone IK failed");
    apply_correction(p.locals[std::size_t(start)], r.start_correction);
    apply_correction(p.locals[std::size_t(middle)], r.middle_correction);
    LocalToModelJob{p.skeleton, p.locals, p.models, glm::mat4(1.0f), start}.run();
    return r;
}

inline bool finite(const glm::quat& q) {
    return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
inline bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

inline float angle_between(glm::vec3 a, glm::vec3 b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// The angle a unit quaternion turns by, in [0, pi].
inline float turn_angle(const glm::quat& q) { return 2.0f * std::atan2(glm::length(glm::vec3(q.x, q.y, q.z)), std::abs(q.w)); }

}  // namespace motion_test
