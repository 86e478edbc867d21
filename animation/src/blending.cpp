#include <sinew/animation/blending.hpp>
#include <sinew/animation/sampling.hpp>

#include <algorithm>
#include <cmath>

namespace sinew::animation {

namespace {

inline float dot4(const glm::quat& a, const glm::quat& b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }

inline glm::quat nlerp_shortest(const glm::quat& a, const glm::quat& b, float s) {
    float sign = dot4(a, b) < 0.0f ? -1.0f : 1.0f;
    glm::quat q = a * (1.0f - s) + b * (s * sign);
    float len2 = dot4(q, q);
    return len2 > 0.0f ? q * (1.0f / std::sqrt(len2)) : a;
}

}  // namespace

bool BlendingJob::validate() const {
    std::size_t n = output.size();
    if (rest.size() < n) return false;
    for (const BlendLayer& l : layers)
        if (l.pose.size() < n || (!l.joint_weights.empty() && l.joint_weights.size() < n)) return false;
    for (const AdditiveLayer& l : additive)
        if (l.pose.size() < n || l.reference.size() < n ||
            (!l.joint_weights.empty() && l.joint_weights.size() < n))
            return false;
    return true;
}

bool BlendingJob::run() const {
    if (!validate()) return false;
    const std::size_t n = output.size();
    for (std::size_t j = 0; j < n; ++j) {
        glm::vec3 t(0.0f), s(0.0f);
        glm::quat r(0.0f, 0.0f, 0.0f, 0.0f);
        glm::quat first(1.0f, 0.0f, 0.0f, 0.0f);
        bool have_first = false;
        float total = 0.0f;
        for (const BlendLayer& l : layers) {
            float w = l.weight * (l.joint_weights.empty() ? 1.0f : l.joint_weights[j]);
            if (!(w > 0.0f)) continue;
            const Transform& p = l.pose[j];
            if (!have_first) {
                first = p.rotation;
                have_first = true;
            }
            // q and -q are the same rotation; align signs so the sum does not cancel.
            float sign = dot4(first, p.rotation) < 0.0f ? -1.0f : 1.0f;
            t += p.translation * w;
            s += p.scale * w;
            r = r + p.rotation * (w * sign);
            total += w;
        }
        Transform out;
        if (!(total > 0.0f) || total < threshold) {  // (a threshold of 0 still divides by nothing)
            out = rest[j];
        } else {
            float inv = 1.0f / total;
            out.translation = t * inv;
            out.scale = s * inv;
            float len2 = dot4(r, r);
            out.rotation = len2 > 0.0f ? r * (1.0f / std::sqrt(len2)) : first;
        }
        for (const AdditiveLayer& l : additive) {
            float w = l.weight * (l.joint_weights.empty() ? 1.0f : l.joint_weights[j]);
            if (w == 0.0f || !std::isfinite(w)) continue;  // NaN skipped, as the layers above skip it
            const Transform& p = l.pose[j];
            const Transform& ref = l.reference[j];
            out.translation += (p.translation - ref.translation) * w;
            glm::quat delta = glm::conjugate(ref.rotation) * p.rotation;
            out.rotation = glm::normalize(out.rotation * slerp_shortest(glm::quat(1, 0, 0, 0), delta, w));
            glm::vec3 ratio(ref.scale.x != 0.0f ? p.scale.x / ref.scale.x : 1.0f,
                            ref.scale.y != 0.0f ? p.scale.y / ref.scale.y : 1.0f,
                            ref.scale.z != 0.0f ? p.scale.z / ref.scale.z : 1.0f);
            out.scale *= glm::vec3(1.0f) + (ratio - glm::vec3(1.0f)) * w;
        }
        output[j] = out;
    }
    return true;
}

float crossfade_weight(float elapsed, float duration) {
    if (!(duration > 0.0f)) return 1.0f;
    if (std::isnan(elapsed)) return 0.0f;
    float x = std::clamp(elapsed / duration, 0.0f, 1.0f);
    return x * x * (3.0f - 2.0f * x);
}

bool CrossFadeJob::validate() const { return from.size() >= output.size() && to.size() >= output.size(); }

bool CrossFadeJob::run() const {
    if (!validate()) return false;
    const float w = crossfade_weight(elapsed, duration);
    for (std::size_t j = 0; j < output.size(); ++j) {
        const Transform& a = from[j];
        const Transform& b = to[j];
        Transform out;
        out.translation = a.translation + (b.translation - a.translation) * w;
        out.scale = a.scale + (b.scale - a.scale) * w;
        out.rotation = nlerp_shortest(a.rotation, b.rotation, w);
        output[j] = out;
    }
    return true;
}

}  // namespace sinew::animation
