#include <sinew/animation/error.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/root_motion.hpp>

#include "affine.hpp"

#include <glm/gtc/constants.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>

namespace sinew::animation {

namespace {

glm::vec3 turn(float yaw, const glm::vec3& v) {
    const float c = std::cos(yaw), s = std::sin(yaw);
    return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The turn about +Y in a rotation (the twist of its swing-twist split about Y).
float yaw_of(const glm::quat& q) {
    if (std::abs(q.y) < 1e-12f && std::abs(q.w) < 1e-12f) return 0.0f;
    return 2.0f * std::atan2(q.y, q.w);
}

Motion power(Motion m, std::int64_t k) {
    if (k < 0) {
        m = inverse(m);
        k = -k;
    }
    Motion result;
    while (k) {
        if (k & 1) result = compose(result, m);
        m = compose(m, m);
        k >>= 1;
    }
    return result;
}

}  // namespace

Motion compose(const Motion& a, const Motion& b) { return {a.translation + turn(a.yaw, b.translation), a.yaw + b.yaw}; }

Motion inverse(const Motion& m) { return {-turn(-m.yaw, m.translation), -m.yaw}; }

glm::mat4 to_matrix(const Motion& m) {
    glm::mat4 r = glm::mat4_cast(glm::angleAxis(m.yaw, glm::vec3(0, 1, 0)));
    r[3] = glm::vec4(m.translation, 1.0f);
    return r;
}

MotionTrack::MotionTrack(std::string name, float duration, std::vector<float> times,
                         std::vector<glm::vec3> translations, std::vector<float> yaws, std::int32_t joint)
    : name_(std::move(name)), duration_(duration), times_(std::move(times)), translations_(std::move(translations)),
      yaws_(std::move(yaws)), joint_(joint) {
    auto where = [&] { return "motion track '" + name_ + "'"; };
    if (!std::isfinite(duration) || duration < 0.0f)
        throw Error(where() + ": duration " + std::to_string(duration) + " is not a finite number >= 0");
    if (times_.empty()) throw Error(where() + ": no keys");
    if (translations_.size() != times_.size() || yaws_.size() != times_.size())
        throw Error(where() + ": " + std::to_string(times_.size()) + " keys but " +
                    std::to_string(translations_.size()) + " translations and " + std::to_string(yaws_.size()) +
                    " yaws");
    for (std::size_t k = 0; k < times_.size(); ++k) {
        if (!std::isfinite(times_[k]) || !finite(translations_[k]) || !std::isfinite(yaws_[k]))
            throw Error(where() + ": key " + std::to_string(k) + " is not finite");
        if (k && times_[k] < times_[k - 1])
            throw Error(where() + ": key " + std::to_string(k) + " time " + std::to_string(times_[k]) +
                        " s comes before the previous key's " + std::to_string(times_[k - 1]) + " s");
    }
    if (times_.front() != 0.0f || times_.back() != duration)
        throw Error(where() + ": keys must run from 0 to the duration " + std::to_string(duration) + " s, not " +
                    std::to_string(times_.front()) + " to " + std::to_string(times_.back()));
    if (glm::length(translations_.front()) > 0.0f || yaws_.front() != 0.0f)
        throw Error(where() + ": the first key must be no motion");
}

Motion MotionTrack::sample(float t) const {
    const std::size_t n = times_.size();
    if (n == 0) return {};
    if (!(t > times_[0])) return {translations_[0], yaws_[0]};
    const auto after = std::size_t(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
    if (after == n) return {translations_[n - 1], yaws_[n - 1]};
    const std::size_t k = after - 1;
    const float dt = times_[after] - times_[k];
    const float s = dt > 0.0f ? (t - times_[k]) / dt : 1.0f;
    return {translations_[k] + (translations_[after] - translations_[k]) * s, yaws_[k] + (yaws_[after] - yaws_[k]) * s};
}

Motion MotionTrack::at(double t, Wrap wrap) const {
    if (!std::isfinite(t) || !(duration_ > 0.0f)) return sample(0.0f);
    const double d = duration_;
    if (wrap == Wrap::clamp) return sample(float(std::clamp(t, 0.0, d)));
    if (!detail::loops_fit(t, d)) return sample(0.0f);
    const double k = std::floor(t / d);
    const float local = float(std::clamp(t - k * d, 0.0, d));
    return compose(power(cycle(), std::int64_t(k)), sample(local));
}

MotionTrack extract_root_motion(Clip& clip, const Skeleton& skeleton, std::string_view joint,
                                MotionExtraction settings) {
    settings.joint = skeleton.find(joint);
    if (settings.joint < 0)
        throw Error("extract_root_motion: clip '" + clip.name() + "': no joint named '" + std::string(joint) + "'");
    return extract_root_motion(clip, skeleton, settings);
}

MotionTrack extract_root_motion(Clip& clip, const Skeleton& skeleton, const MotionExtraction& settings) {
    const std::string where = "extract_root_motion: clip '" + clip.name() + "'";
    if (clip.joint_count() != skeleton.size())
        throw Error(where + ": the clip has " + std::to_string(clip.joint_count()) + " joints, the skeleton " +
                    std::to_string(skeleton.size()));
    if (settings.joint < 0 || std::size_t(settings.joint) >= skeleton.size())
        throw Error(where + ": joint " + std::to_string(settings.joint) + " does not exist (the skeleton has " +
                    std::to_string(skeleton.size()) + ")");
    if (!settings.x && !settings.y && !settings.z && !settings.yaw)
        throw Error(where + ": nothing to extract (x, y, z and yaw all off)");
    const auto j = std::size_t(settings.joint);
    const float d = clip.duration();

    std::vector<float> times{0.0f, d};
    for (auto t : clip.translation(j).times) times.push_back(t);
    for (auto t : clip.rotation(j).times) times.push_back(t);
    for (float& t : times) t = std::clamp(t, 0.0f, d);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());

    SamplingContext context(clip);
    Pose locals(skeleton);
    std::vector<glm::mat4> models(skeleton.size());
    std::vector<glm::vec3> translations, new_translations;
    std::vector<float> yaws;
    std::vector<glm::quat> new_rotations;
    glm::vec3 start(0.0f);
    glm::quat start_rotation(1, 0, 0, 0);
    float previous_yaw = 0.0f;
    for (std::size_t k = 0; k < times.size(); ++k) {
        SamplingJob{&clip, times[k], Wrap::clamp, &context, skeleton.rest(), locals}.run();
        LocalToModelJob{&skeleton, locals, models}.run();
        const glm::mat4& model = models[j];
        const glm::vec3 position(model[3]);
        const glm::quat rotation = detail::rotation_of(model);
        const glm::vec3 selected(settings.x ? position.x : 0.0f, settings.y ? position.y : 0.0f,
                                 settings.z ? position.z : 0.0f);
        if (k == 0) {
            start = selected;
            start_rotation = rotation;
        }
        float yaw = 0.0f;
        if (settings.yaw && k > 0) {
            yaw = yaw_of(rotation * glm::inverse(start_rotation));
            // Unwrapped: a clip that turns round more than once keeps counting.
            yaw += glm::two_pi<float>() * std::round((previous_yaw - yaw) / glm::two_pi<float>());
        }
        previous_yaw = yaw;
        const Motion motion{k == 0 ? glm::vec3(0.0f) : selected - turn(yaw, start), yaw};
        translations.push_back(motion.translation);
        yaws.push_back(motion.yaw);

        const std::int32_t p = skeleton.parent(j);
        const glm::mat4 parent = p < 0 ? glm::mat4(1.0f) : models[std::size_t(p)];
        const Transform local = decompose(glm::inverse(parent) * glm::inverse(to_matrix(motion)) * model);
        new_translations.push_back(local.translation);
        glm::quat q = local.rotation;
        if (!new_rotations.empty() && glm::dot(q, new_rotations.back()) < 0.0f) q = -q;
        new_rotations.push_back(q);
    }
    MotionTrack track(clip.name(), d, times, std::move(translations), std::move(yaws), settings.joint);
    clip.set_translation(j, times, new_translations);
    clip.set_rotation(j, times, new_rotations);
    return track;
}

bool RootMotionJob::validate() const {
    if (!track || !output || !std::isfinite(from) || !std::isfinite(to)) return false;
    const double d = track->duration();
    return wrap == Wrap::clamp || !(d > 0.0) || (detail::loops_fit(from, d) && detail::loops_fit(to, d));
}

bool RootMotionJob::run() const {
    if (!validate()) return false;
    const double d = track->duration();
    if (wrap == Wrap::clamp || !(d > 0.0)) {
        *output = compose(inverse(track->at(from, wrap)), track->at(to, wrap));
        return true;
    }
    // at(t) = cycle^k * sample(t - k d): between two times only the loops between them count,
    // so a game's playback time can grow without the delta losing precision or speed.
    const double k_from = std::floor(from / d), k_to = std::floor(to / d);
    const Motion a = track->sample(float(std::clamp(from - k_from * d, 0.0, d)));
    const Motion b = track->sample(float(std::clamp(to - k_to * d, 0.0, d)));
    const auto loops = std::int64_t(k_to - k_from);
    *output = loops == 0 ? compose(inverse(a), b) : compose(compose(inverse(a), power(track->cycle(), loops)), b);
    return true;
}

bool MotionBlendJob::validate() const { return output && weights.size() >= motions.size(); }

bool MotionBlendJob::run() const {
    if (!validate()) return false;
    Motion sum;
    float total = 0.0f;
    for (std::size_t i = 0; i < motions.size(); ++i) {
        const float w = weights[i];
        if (!(w > 0.0f)) continue;
        sum.translation += w * motions[i].translation;
        sum.yaw += w * motions[i].yaw;
        total += w;
    }
    if (!(total > 0.0f) || !(total >= threshold)) {
        *output = {};
        return true;
    }
    *output = {sum.translation / total, sum.yaw / total};
    return true;
}

}  // namespace sinew::animation
