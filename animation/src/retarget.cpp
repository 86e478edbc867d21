#include <sinew/animation/error.hpp>
#include <sinew/animation/retarget.hpp>
#include <sinew/animation/sampling.hpp>

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <tuple>
#include <cmath>

namespace sinew::animation {

namespace {

// The rotation taking direction a onto direction b by the smallest angle (neither need be unit).
glm::quat shortest_arc(const glm::vec3& a, const glm::vec3& b) {
    const float la = glm::length(a), lb = glm::length(b);
    if (la <= 0.0f || lb <= 0.0f) return glm::quat(1, 0, 0, 0);
    const glm::vec3 u = a / la, v = b / lb;
    const float d = glm::dot(u, v);
    if (d < -0.999999f) {
        // Opposite: any axis across them.
        glm::vec3 axis = glm::cross(glm::vec3(1, 0, 0), u);
        if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0, 1, 0), u);
        return glm::angleAxis(glm::pi<float>(), glm::normalize(axis));
    }
    const glm::vec3 c = glm::cross(u, v);
    return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

// The same for the per-frame aim, with one square root less: (|a||b| + a.b, a x b), normalised.
// Directions within 1e-6 rad of opposite get no turn (the rest alignment already points the
// bone the source's way, so that case is a degenerate bone, not a half turn).
glm::quat aim_arc(const glm::vec3& a, const glm::vec3& b) {
    const float ab = std::sqrt(glm::dot(a, a) * glm::dot(b, b));
    const float w = ab + glm::dot(a, b);
    if (!(w > 1e-12f * ab)) return glm::quat(1, 0, 0, 0);
    const glm::vec3 c = glm::cross(a, b);
    return glm::normalize(glm::quat(w, c.x, c.y, c.z));
}

// Unit quaternions: the inverse is the conjugate.
glm::quat conjugate(const glm::quat& q) { return glm::quat(q.w, -q.x, -q.y, -q.z); }

struct WorldRest {
    std::vector<glm::quat> rotations;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> scales;
};

// T, R, S composed down the hierarchy (exact for uniform scale), as RetargetJob does.
WorldRest world_of(std::span<const std::int32_t> parents, std::span<const Transform> locals) {
    WorldRest w;
    w.rotations.resize(parents.size());
    w.positions.resize(parents.size());
    w.scales.resize(parents.size());
    for (std::size_t j = 0; j < parents.size(); ++j) {
        const Transform& l = locals[j];
        const std::int32_t p = parents[j];
        if (p < 0) {
            w.rotations[j] = l.rotation;
            w.positions[j] = l.translation;
            w.scales[j] = l.scale;
        } else {
            const auto pp = std::size_t(p);
            w.rotations[j] = w.rotations[pp] * l.rotation;
            w.positions[j] = w.positions[pp] + w.rotations[pp] * (w.scales[pp] * l.translation);
            w.scales[j] = w.scales[pp] * l.scale;
        }
    }
    return w;
}

// A length under which a bone counts as none: 1e-4 of the skeleton's extent.
float tiny_length(const std::vector<glm::vec3>& positions) {
    glm::vec3 lo(0.0f), hi(0.0f);
    if (!positions.empty()) lo = hi = positions[0];
    for (const glm::vec3& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return std::max(1e-4f * glm::length(hi - lo), 1e-12f);
}

std::string quoted(const std::string& name) { return "'" + name + "'"; }

}  // namespace

Retargeter::Retargeter(const Skeleton& source, const Skeleton& target, const JointMap& map,
                       const RetargetOptions& options)
    : source_parents_(source.parents().begin(), source.parents().end()),
      source_rest_(source.rest().begin(), source.rest().end()),
      target_parents_(target.parents().begin(), target.parents().end()),
      target_rest_(target.rest().begin(), target.rest().end()),
      target_(target.size()),
      source_ground_(options.source_ground),
      target_ground_(options.target_ground) {
    const std::size_t ns = source.size(), nt = target.size();
    if (map.pairs.empty()) throw Error("retarget: the map pairs no joints");
    if (!std::isfinite(options.root_scale) || options.root_scale < 0.0f || !std::isfinite(options.source_ground) ||
        !std::isfinite(options.target_ground))
        throw Error("retarget: root scale and ground heights must be finite (the scale 0 or more)");

    // ---- Names to joints, one to one.
    std::vector<std::int32_t> target_of(ns, -1), source_of(nt, -1);
    for (const JointPair& pair : map.pairs) {
        const std::int32_t s = source.find(pair.source), t = target.find(pair.target);
        if (s < 0)
            throw Error("retarget: the map names source joint " + quoted(pair.source) +
                        ", which the source skeleton does not have");
        if (t < 0)
            throw Error("retarget: the map names target joint " + quoted(pair.target) +
                        ", which the target skeleton does not have");
        if (target_of[std::size_t(s)] >= 0)
            throw Error("retarget: source joint " + quoted(pair.source) + " is mapped twice (to " +
                        quoted(target.name(std::size_t(target_of[std::size_t(s)]))) + " and " + quoted(pair.target) + ")");
        if (source_of[std::size_t(t)] >= 0)
            throw Error("retarget: source joints " + quoted(source.name(std::size_t(source_of[std::size_t(t)]))) + " and " +
                        quoted(pair.source) + " both map to target joint " + quoted(pair.target));
        target_of[std::size_t(s)] = t;
        source_of[std::size_t(t)] = s;
    }
    mapped_count_ = map.pairs.size();

    // ---- The map's tree: each mapped joint's nearest mapped ancestor, on both sides.
    auto nearest_mapped = [](std::span<const std::int32_t> parents, const std::vector<std::int32_t>& mapped,
                             std::int32_t j) {
        for (std::int32_t a = parents[std::size_t(j)]; a >= 0; a = parents[std::size_t(a)])
            if (mapped[std::size_t(a)] >= 0) return a;
        return std::int32_t(-1);
    };
    std::vector<std::int32_t> map_parent(ns, -1);
    std::vector<std::int32_t> tops;
    for (std::size_t s = 0; s < ns; ++s) {
        if (target_of[s] < 0) continue;
        map_parent[s] = nearest_mapped(source_parents_, target_of, std::int32_t(s));
        if (map_parent[s] < 0) tops.push_back(std::int32_t(s));
    }
    if (tops.size() > 1) {
        // Where the root would be: the two tops' common ancestor.
        auto ancestors = [&](std::int32_t j) {
            std::vector<std::int32_t> chain;
            for (; j >= 0; j = source_parents_[std::size_t(j)]) chain.push_back(j);
            return chain;
        };
        const auto a = ancestors(tops[0]), b = ancestors(tops[1]);
        std::int32_t common = -1;
        for (std::int32_t j : a)
            if (std::find(b.begin(), b.end(), j) != b.end()) {
                common = j;
                break;
            }
        throw Error("retarget: the map leaves the root unmapped: source joints " + quoted(source.name(std::size_t(tops[0]))) +
                    " and " + quoted(source.name(std::size_t(tops[1]))) + " have no mapped ancestor in common" +
                    (common >= 0 ? " (map " + quoted(source.name(std::size_t(common))) + ")" : " (they are in separate trees)"));
    }
    source_root_ = tops[0];
    target_root_ = target_of[std::size_t(source_root_)];
    for (std::size_t s = 0; s < ns; ++s) {
        if (target_of[s] < 0) continue;
        const std::int32_t t = target_of[s];
        const std::int32_t expected = map_parent[s] < 0 ? -1 : target_of[std::size_t(map_parent[s])];
        const std::int32_t actual = nearest_mapped(target_parents_, source_of, t);
        if (actual != expected) {
            const std::string under = actual < 0 ? "no mapped joint" : quoted(target.name(std::size_t(actual)));
            if (expected < 0)
                throw Error("retarget: the map's root " + quoted(source.name(s)) + " -> " + quoted(target.name(std::size_t(t))) +
                            " is not above every mapped target joint: it hangs under " + under);
            throw Error("retarget: the hierarchies differ: source " + quoted(source.name(s)) + " hangs under " +
                        quoted(source.name(std::size_t(map_parent[s]))) + ", but its target " +
                        quoted(target.name(std::size_t(t))) + " under " + under + ", not " +
                        quoted(target.name(std::size_t(expected))));
        }
    }

    // ---- Rest poses in world space.
    const WorldRest sw = world_of(source_parents_, source_rest_);
    const WorldRest tw = world_of(target_parents_, target_rest_);
    // Both rest poses are inverted below (a parent's scale, the root's ancestors' matrix): a
    // joint scaled to nothing there has no inverse.
    for (const auto& [rest, skeleton, which] : {std::tuple{&sw, &source, "source"}, std::tuple{&tw, &target, "target"}})
        for (std::size_t j = 0; j < rest->scales.size(); ++j) {
            const glm::vec3 s = rest->scales[j];
            if (!(std::abs(s.x) > 0.0f && std::abs(s.y) > 0.0f && std::abs(s.z) > 0.0f) || !std::isfinite(s.x) ||
                !std::isfinite(s.y) || !std::isfinite(s.z))
                throw Error(std::string("retarget: ") + which + " joint " + quoted(skeleton->name(j)) +
                            " is scaled to nothing (or not finite) in its rest pose");
        }
    const float source_tiny = tiny_length(sw.positions), target_tiny = tiny_length(tw.positions);
    std::vector<std::vector<std::int32_t>> children(ns);
    for (std::size_t s = 0; s < ns; ++s)
        if (target_of[s] >= 0 && map_parent[s] >= 0) children[std::size_t(map_parent[s])].push_back(std::int32_t(s));

    // The points a joint's rest direction is read from: its mapped children, or where a child
    // sits on the joint itself on either side (CMU's Neck, LeftShoulder), that child's own.
    auto effective = [&](std::int32_t origin) {
        std::vector<std::int32_t> points, stack(children[std::size_t(origin)].rbegin(), children[std::size_t(origin)].rend());
        const glm::vec3 so = sw.positions[std::size_t(origin)], to = tw.positions[std::size_t(target_of[std::size_t(origin)])];
        while (!stack.empty()) {
            const std::int32_t c = stack.back();
            stack.pop_back();
            const float ls = glm::length(sw.positions[std::size_t(c)] - so);
            const float lt = glm::length(tw.positions[std::size_t(target_of[std::size_t(c)])] - to);
            if (ls > source_tiny && lt > target_tiny) points.push_back(c);
            else stack.insert(stack.end(), children[std::size_t(c)].rbegin(), children[std::size_t(c)].rend());
        }
        return points;
    };

    // ---- Rest alignment, a world rotation per mapped joint taking the target's rest onto the
    // source's, parents first (a parent's index is below its children's).
    //  - A joint with one child turns the target bone onto the source bone by the smallest
    //    rotation from its parent's alignment (T-pose arms against A-pose arms, other bone axes).
    //  - A joint with several (hips, chest) or none (hands, feet without toes, head) keeps its
    //    parent's alignment: its rest relation to the parent bone is the target's own.
    //  - The root has no parent: both skeletons stand upright (+Y), so only the facing differs,
    //    a turn about +Y fitted to its children around their centre.
    std::vector<glm::quat> align(ns, glm::quat(1, 0, 0, 0));
    for (std::size_t s = 0; s < ns; ++s) {
        if (target_of[s] < 0) continue;
        const auto t = std::size_t(target_of[s]);
        const std::vector<std::int32_t> points = effective(std::int32_t(s));
        const glm::quat parent = map_parent[s] < 0 ? glm::quat(1, 0, 0, 0) : align[std::size_t(map_parent[s])];
        if (points.size() == 1) {
            const auto c = std::size_t(points[0]);
            const glm::vec3 vs = sw.positions[c] - sw.positions[s];
            const glm::vec3 vt = tw.positions[std::size_t(target_of[c])] - tw.positions[t];
            align[s] = glm::normalize(shortest_arc(parent * vt, vs) * parent);
        } else if (map_parent[s] < 0 && points.size() > 1) {
            glm::vec3 cs(0.0f), ct(0.0f);
            for (std::int32_t c : points) {
                cs += sw.positions[std::size_t(c)];
                ct += tw.positions[std::size_t(target_of[std::size_t(c)])];
            }
            cs /= float(points.size());
            ct /= float(points.size());
            double cross = 0.0, dot = 0.0;
            for (std::int32_t c : points) {
                const glm::vec3 a = tw.positions[std::size_t(target_of[std::size_t(c)])] - ct;
                const glm::vec3 b = sw.positions[std::size_t(c)] - cs;
                cross += double(a.z) * b.x - double(a.x) * b.z;  // (a x b).y
                dot += double(a.x) * b.x + double(a.z) * b.z;
            }
            const double angle = std::abs(cross) + std::abs(dot) > 1e-20 ? std::atan2(cross, dot) : 0.0;
            align[s] = glm::angleAxis(float(angle), glm::vec3(0, 1, 0));
        } else {
            align[s] = parent;
        }
    }

    // ---- Per target joint: the constant offset, and the bone direction corrected each frame
    // where a joint has one mapped child (unmapped joints between, e.g. CMU's Neck1, make the
    // source bone bend where the target's cannot).
    for (std::size_t t = 0; t < nt; ++t) {
        TargetJoint& j = target_[t];
        const std::int32_t s = source_of[t];
        if (s < 0) continue;
        j.kind = s == source_root_ ? Kind::root : Kind::mapped;
        j.source = s;
        const auto si = std::size_t(s);
        j.offset = glm::normalize(glm::inverse(sw.rotations[si]) * align[si] * tw.rotations[t]);
        if (target_parents_[t] >= 0) j.parent_scale_inverse = 1.0f / tw.scales[std::size_t(target_parents_[t])];
        if (children[si].size() == 1) {
            const auto c = std::size_t(children[si][0]);
            const glm::vec3 vs = sw.positions[c] - sw.positions[si];
            const glm::vec3 vt = tw.positions[std::size_t(target_of[c])] - tw.positions[t];
            if (glm::length(vs) > source_tiny && glm::length(vt) > target_tiny) {
                j.aim = true;
                j.source_child = std::int32_t(c);
                j.child_direction = glm::inverse(tw.rotations[t]) * vt;
            }
        }
    }

    // The root's ancestors are unmapped, so they stay at rest: their matrix is fixed.
    glm::mat4 parent(1.0f);
    std::vector<std::int32_t> chain;
    for (std::int32_t a = target_parents_[std::size_t(target_root_)]; a >= 0; a = target_parents_[std::size_t(a)])
        chain.push_back(a);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) parent = parent * to_matrix(target_rest_[std::size_t(*it)]);
    target_root_parent_inverse_ = glm::inverse(parent);

    // ---- The hip-height ratio, both skeletons in the source's rest pose: the source as it
    // stands, the target retargeted from it (root scale 1, which heights do not depend on).
    if (options.root_scale > 0.0f) {
        root_scale_ = options.root_scale;
    } else {
        root_scale_ = 1.0f;
        RetargetContext context(*this);
        std::vector<Transform> aligned(nt);
        RetargetJob{this, &context, source_rest_, aligned}.run();
        const WorldRest ta = world_of(target_parents_, aligned);
        const glm::vec3 source_top = sw.positions[std::size_t(source_root_)];
        const glm::vec3 target_top = ta.positions[std::size_t(target_root_)];
        // The feet: the mapped leaves hanging at least 3/4 as far below the root as the lowest
        // one, both legs averaged (CMU's subject has legs 2% apart in length). Hands hanging at
        // the sides of an A-pose source stay out.
        float deepest = 0.0f, source_reach = 0.0f, target_reach = 0.0f;
        for (std::size_t s = 0; s < ns; ++s) {
            if (target_of[s] < 0) continue;
            const auto t = std::size_t(target_of[s]);
            if (children[s].empty()) deepest = std::max(deepest, source_top.y - sw.positions[s].y);
            source_reach = std::max(source_reach, glm::length(sw.positions[s] - source_top));
            target_reach = std::max(target_reach, glm::length(ta.positions[t] - target_top));
        }
        double source_height = 0.0, target_height = 0.0;
        for (std::size_t s = 0; s < ns; ++s) {
            if (target_of[s] < 0 || !children[s].empty() || source_top.y - sw.positions[s].y < 0.75f * deepest) continue;
            source_height += source_top.y - sw.positions[s].y;
            target_height += target_top.y - ta.positions[std::size_t(target_of[s])].y;
        }
        // Without legs below the root (an arm alone), the mapped joints' reach from the root.
        if (source_height > 10.0 * source_tiny && target_height > 10.0 * target_tiny)
            root_scale_ = float(target_height / source_height);
        else if (source_reach > source_tiny && target_reach > target_tiny)
            root_scale_ = target_reach / source_reach;
    }
}

void RetargetContext::bind(const Retargeter& retargeter) {
    retargeter_ = &retargeter;
    source_rotations_.assign(retargeter.source_size(), glm::quat(1, 0, 0, 0));
    source_positions_.assign(retargeter.source_size(), glm::vec3(0.0f));
    source_scales_.assign(retargeter.source_size(), glm::vec3(1.0f));
    target_rotations_.assign(retargeter.target_size(), glm::quat(1, 0, 0, 0));
}

bool RetargetJob::validate() const {
    return retargeter && context && context->retargeter_ == retargeter && retargeter->target_root_ >= 0 &&
           source.size() == retargeter->source_size() && output.size() == retargeter->target_size() &&
           context->source_rotations_.size() == retargeter->source_size() &&
           context->target_rotations_.size() == retargeter->target_size();
}

bool RetargetJob::run() const {
    if (!validate()) return false;
    const Retargeter& r = *retargeter;
    RetargetContext& c = *context;
    glm::quat* sr = c.source_rotations_.data();
    glm::vec3* sp = c.source_positions_.data();
    glm::vec3* ss = c.source_scales_.data();
    for (std::size_t j = 0; j < source.size(); ++j) {
        const Transform& l = source[j];
        const std::int32_t p = r.source_parents_[j];
        if (p < 0) {
            sr[j] = l.rotation;
            sp[j] = l.translation;
            ss[j] = l.scale;
        } else {
            const auto pp = std::size_t(p);
            sr[j] = sr[pp] * l.rotation;
            sp[j] = sp[pp] + sr[pp] * (ss[pp] * l.translation);
            ss[j] = ss[pp] * l.scale;
        }
    }
    glm::quat* tr = c.target_rotations_.data();
    for (std::size_t t = 0; t < output.size(); ++t) {
        const Retargeter::TargetJoint& tj = r.target_[t];
        const Transform& rest = r.target_rest_[t];
        const std::int32_t p = r.target_parents_[t];
        const glm::quat parent = p < 0 ? glm::quat(1, 0, 0, 0) : tr[std::size_t(p)];
        Transform& out = output[t];
        out = rest;
        if (tj.kind == Retargeter::Kind::unmapped) {
            tr[t] = parent * rest.rotation;
            continue;
        }
        const auto s = std::size_t(tj.source);
        glm::quat world = sr[s] * tj.offset;
        if (tj.aim) world = aim_arc(world * tj.child_direction, sp[std::size_t(tj.source_child)] - sp[s]) * world;
        out.rotation = glm::normalize(conjugate(parent) * world);
        tr[t] = world;
        const Transform& moved = source[s];
        const Transform& still = r.source_rest_[s];
        if (tj.kind == Retargeter::Kind::mapped && moved.translation != still.translation) {
            // The source's change of this bone, in world space, scaled into the target parent's frame.
            glm::vec3 change = moved.translation - still.translation;
            if (const std::int32_t ps = r.source_parents_[s]; ps >= 0)
                change = sr[std::size_t(ps)] * (ss[std::size_t(ps)] * change);
            out.translation += tj.parent_scale_inverse * (conjugate(parent) * (r.root_scale_ * change));
        }
        if (tj.kind == Retargeter::Kind::root) {
            const glm::vec3 from = sp[s];
            const float k = r.root_scale_;
            const glm::vec3 to(k * from.x, r.target_ground_ + k * (from.y - r.source_ground_), k * from.z);
            out.translation = glm::vec3(r.target_root_parent_inverse_ * glm::vec4(to, 1.0f));
        }
    }
    return true;
}

Clip retarget_clip(const Retargeter& retargeter, const Clip& source, const RetargetClipOptions& options) {
    if (source.joint_count() != retargeter.source_size())
        throw Error("retarget: clip '" + source.name() + "' has " + std::to_string(source.joint_count()) +
                    " joints, the source skeleton " + std::to_string(retargeter.source_size()));
    if (!std::isfinite(options.sample_rate) || options.sample_rate < 0.0f)
        throw Error("retarget: the sample rate must be a finite number >= 0");
    const float duration = source.duration();

    std::vector<float> times{0.0f, duration};
    if (options.sample_rate > 0.0f) {
        constexpr double max_keys = 1e6;
        const double keys = std::ceil(double(duration) * options.sample_rate);
        if (keys > max_keys)
            throw Error("retarget: clip '" + source.name() + "': " + std::to_string(options.sample_rate) +
                        " keys a second over " + std::to_string(duration) + " s is more than 1,000,000 keys");
        const auto steps = std::size_t(keys);
        for (std::size_t k = 1; k < steps; ++k) times.push_back(float(double(k) / options.sample_rate));
    } else {
        for (std::size_t j = 0; j < source.joint_count(); ++j) {
            for (float t : source.translation(j).times) times.push_back(t);
            for (float t : source.rotation(j).times) times.push_back(t);
            for (float t : source.scale(j).times) times.push_back(t);
        }
    }
    for (float& t : times) t = std::clamp(t, 0.0f, duration);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());

    const std::size_t nt = retargeter.target_size();
    std::vector<std::size_t> mapped;
    for (std::size_t t = 0; t < nt; ++t)
        if (retargeter.kind(t) != Retargeter::Kind::unmapped) mapped.push_back(t);
    std::vector<std::vector<glm::quat>> rotations(mapped.size(), std::vector<glm::quat>(times.size()));
    std::vector<std::vector<glm::vec3>> translations(mapped.size(), std::vector<glm::vec3>(times.size()));

    SamplingContext sampling(source);
    RetargetContext context(retargeter);
    std::vector<Transform> locals(retargeter.source_rest().begin(), retargeter.source_rest().end());
    std::vector<Transform> output(nt);
    for (std::size_t k = 0; k < times.size(); ++k) {
        SamplingJob{&source, times[k], Wrap::clamp, &sampling, retargeter.source_rest(), locals}.run();
        RetargetJob{&retargeter, &context, locals, output}.run();
        for (std::size_t m = 0; m < mapped.size(); ++m) {
            glm::quat q = output[mapped[m]].rotation;
            // One hemisphere along the track, so keys interpolate (and compress) the short way.
            if (k > 0 && glm::dot(q, rotations[m][k - 1]) < 0.0f) q = -q;
            rotations[m][k] = q;
            translations[m][k] = output[mapped[m]].translation;
        }
    }

    Clip clip(options.name.empty() ? source.name() : options.name, duration, nt);
    for (std::size_t m = 0; m < mapped.size(); ++m) {
        clip.set_rotation(mapped[m], times, rotations[m]);
        // Translation tracks where they move: the root, and joints whose source moves them.
        const glm::vec3 rest = retargeter.target_rest()[mapped[m]].translation;
        const bool moves = std::any_of(translations[m].begin(), translations[m].end(),
                                       [&](const glm::vec3& v) { return v != rest; });
        if (moves || retargeter.kind(mapped[m]) == Retargeter::Kind::root)
            clip.set_translation(mapped[m], times, translations[m]);
    }
    for (const FloatTrack& track : source.float_tracks()) clip.add_float_track(track);
    return clip;
}

}  // namespace sinew::animation
