#pragma once
// Retargeting: a clip made for one skeleton (motion capture, another character) played on
// another skeleton with its own proportions, rest pose and bone axes.
//
// Joints are paired by a JointMap (source name -> target name): a file's (import::read_joint_map
// reads the JSON form) or the built-in humanoid map, which finds the usual roles (hips, spine,
// chest, neck, head, clavicles, arms, legs, feet, toes) by naming rule and skeleton structure.
//
// What a mapped target joint gets, per frame: the source joint's world-space rotation change
// from the source's rest, applied to the target's rest after a rest-pose alignment, so limb
// directions follow the source whatever the bone axes or rest poses (T-pose against A-pose).
// Its translation and scale stay the target's rest (its own bone lengths), plus, where the
// source moves that joint's translation (a hips bob below a still root), the move, scaled. The
// root (the one mapped joint above all others) gets the source root's position, scaled by the
// ratio of hip heights. Unmapped target joints (fingers, twist joints, a face, intermediate
// spine joints) keep their rest local transform: they follow their parent, which is what their
// skinning was made for; holding a world rest pose instead would tear them off a moving hand.
#include <sinew/animation/clip.hpp>
#include <sinew/animation/skeleton.hpp>
#include <sinew/animation/transform.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sinew::animation {

struct JointPair {
    std::string source;
    std::string target;
};

// Source joint name -> target joint name. The order does not matter.
struct JointMap {
    std::vector<JointPair> pairs;
};

// ---- The built-in humanoid map

enum class HumanoidRole : std::uint8_t {
    hips, spine, spine_middle, chest, neck, head,
    left_clavicle, left_upper_arm, left_forearm, left_hand,
    right_clavicle, right_upper_arm, right_forearm, right_hand,
    left_upper_leg, left_lower_leg, left_foot, left_toe,
    right_upper_leg, right_lower_leg, right_foot, right_toe,
    count
};
inline constexpr std::size_t humanoid_role_count = std::size_t(HumanoidRole::count);
std::string_view role_name(HumanoidRole role);  // "left_upper_arm"

// The joint playing each role, -1 where none does.
//
// Names are split into words (case changes, digits, '_', '.', ':', '-', ' '), a namespace
// ("mixamorig:") and rig prefixes (Bip01, B_, DEF-, Character1_) dropped, the side read from a
// word (Left/L/l, Right/R/r). Fingers (thumb, index, finger...), twist and roll joints and end
// sites never take a role. Then, per side: the hand (hand, wrist) and the foot (foot, ankle) by
// name; the forearm (forearm, elbow, lowerarm), upper arm (arm, upperarm, shoulder),
// clavicle (shoulder, collar, clavicle), lower leg (leg, knee, shin, calf) and upper leg (upleg,
// thigh, hip, leg) as the nearest such ancestor, so "LeftShoulder" is the clavicle above
// "LeftArm" (CMU, Mixamo) and the upper arm below "LeftCollar" (Biovision); the toe below the
// foot. The hips are the common ancestor of the upper legs and the chest, the chest the common
// ancestor of the clavicles (or upper arms), the spine the joints between them: its first joint,
// its last (chest) and, where both skeletons have 3 or more, its middle one. The head is the
// first "head" below the chest (else the last "neck" there), the neck the first "neck" above it.
struct HumanoidJoints {
    std::array<std::int32_t, humanoid_role_count> joints{};
    std::vector<std::int32_t> spine;  // hips (excluded) to chest (included)
    std::int32_t operator[](HumanoidRole role) const { return joints[std::size_t(role)]; }
};
HumanoidJoints find_humanoid(const Skeleton& skeleton);

struct MapReport {
    struct Match {
        HumanoidRole role;
        std::string source, target;
    };
    std::vector<Match> matched;
    std::vector<HumanoidRole> missing_in_source, missing_in_target;  // roles one side lacks
    std::vector<std::string> unmatched_source;  // joints the map leaves out
    std::vector<std::string> unmatched_target;
    // Lines for a person: the pairs, the roles left out and why, the joints left out.
    std::string text() const;
};

// The roles found in both skeletons, paired. Never throws; an empty map (nothing humanoid
// found) is refused by Retargeter.
JointMap humanoid_map(const Skeleton& source, const Skeleton& target, MapReport* report = nullptr);

// ---- Retargeting

struct RetargetOptions {
    // The root's position is scaled by this; 0 uses the hip-height ratio (target / source), the
    // root's height above the lowest mapped joint with both skeletons in the source's rest pose
    // (the target aligned to it), so T-pose against A-pose or splayed BVH legs do not bias it.
    float root_scale = 0.0f;
    // Heights of the ground (+Y is up, sinew's world convention) in each model space: the root's
    // height above the source's ground becomes, scaled, its height above the target's.
    float source_ground = 0.0f;
    float target_ground = 0.0f;
};

// The precomputed pairing of two skeletons (allocates; copies what it needs, so the skeletons
// need not outlive it). Throws sinew::Error with one line for a bad map:
//   "retarget: the map names source joint 'Foo', which the source skeleton does not have"
//   "retarget: the map leaves the root unmapped: source joints 'LeftUpLeg' and 'Spine' have no
//    mapped ancestor in common (map 'Hips')"
//   "retarget: source joints 'LeftArm' and 'LeftForeArm' both map to target joint 'B_UpperArm_Left'"
// and for a source joint mapped twice, an empty map, or a map whose target hierarchy differs
// from the source's (the nearest mapped ancestors must correspond).
class Retargeter {
public:
    enum class Kind : std::uint8_t { unmapped, mapped, root };

    Retargeter() = default;
    Retargeter(const Skeleton& source, const Skeleton& target, const JointMap& map,
               const RetargetOptions& options = {});

    std::size_t source_size() const { return source_parents_.size(); }
    std::size_t target_size() const { return target_.size(); }
    std::int32_t source_root() const { return source_root_; }
    std::int32_t target_root() const { return target_root_; }
    float root_scale() const { return root_scale_; }
    // Per target joint: what drives it, and its source joint (-1 when unmapped).
    Kind kind(std::size_t target_joint) const { return target_[target_joint].kind; }
    std::int32_t source_of(std::size_t target_joint) const { return target_[target_joint].source; }
    std::span<const Transform> source_rest() const { return source_rest_; }
    std::span<const Transform> target_rest() const { return target_rest_; }
    std::size_t mapped_count() const { return mapped_count_; }

private:
    friend struct RetargetJob;
    struct TargetJoint {
        Kind kind = Kind::unmapped;
        bool aim = false;                  // the direction to `child` is corrected each frame
        std::int32_t source = -1;
        std::int32_t source_child = -1;    // aim: the source joint of the one mapped child
        glm::quat offset{1, 0, 0, 0};      // world rotation = source world rotation * offset
        glm::vec3 child_direction{0.0f};   // aim: to the mapped child, in this joint's world frame
        glm::vec3 parent_scale_inverse{1.0f};  // 1 / the parent's world scale (rest: it never changes)
    };
    std::vector<std::int32_t> source_parents_;
    std::vector<Transform> source_rest_;
    std::vector<std::int32_t> target_parents_;
    std::vector<Transform> target_rest_;
    std::vector<TargetJoint> target_;
    std::int32_t source_root_ = -1;
    std::int32_t target_root_ = -1;
    glm::mat4 target_root_parent_inverse_{1.0f};  // the root's unmapped ancestors, at rest
    float root_scale_ = 1.0f;
    float source_ground_ = 0.0f, target_ground_ = 0.0f;
    std::size_t mapped_count_ = 0;
};

// Scratch for RetargetJob: world rotations and positions of both skeletons. Allocates only in
// bind()/the constructor. One per concurrently running job.
class RetargetContext {
public:
    RetargetContext() = default;
    explicit RetargetContext(const Retargeter& retargeter) { bind(retargeter); }
    void bind(const Retargeter& retargeter);

private:
    friend struct RetargetJob;
    const Retargeter* retargeter_ = nullptr;
    std::vector<glm::quat> source_rotations_;
    std::vector<glm::vec3> source_positions_;
    std::vector<glm::vec3> source_scales_;
    std::vector<glm::quat> target_rotations_;
};

// One source pose (local transforms, e.g. from SamplingJob) -> the target's local pose, at run
// time. Source world transforms are composed as T, R, S (exact for uniform scale). No
// allocation, no throw.
struct RetargetJob {
    const Retargeter* retargeter = nullptr;
    RetargetContext* context = nullptr;      // bound to `retargeter`
    std::span<const Transform> source;       // retargeter->source_size() entries
    std::span<Transform> output;             // retargeter->target_size() entries

    bool validate() const;
    bool run() const;  // false (output untouched) when validate() fails
};

struct RetargetClipOptions {
    std::string name;          // empty: the source clip's name
    float sample_rate = 0.0f;  // keys per second; 0: at the source clip's own key times
};

// Offline: the source clip as a clip on the target skeleton, keyed where the source is (every
// key time of any track, plus 0 and the duration) with linear keys: a rotation track per mapped
// joint, a translation track on the root and on joints whose translation moves. It samples, blends and compresses like any clip.
// Float tracks (events, curves) are copied. Throws sinew::Error when the clip does not fit the
// source skeleton.
Clip retarget_clip(const Retargeter& retargeter, const Clip& source, const RetargetClipOptions& options = {});

}  // namespace sinew::animation
