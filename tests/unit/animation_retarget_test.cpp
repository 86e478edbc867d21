// Retargeting on built skeletons: the demo character onto itself, onto a uniformly scaled copy,
// onto a copy standing in a T-pose with other bone axes; the naming rule of the humanoid map on
// the common families; the map errors; the run-time job against the offline clip.
#include <sinew/animation/error.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/retarget.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/demo/character.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

using namespace sinew::animation;
using sinew::Error;

namespace {

const Model& demo() {
    static const Model model = sinew::demo::make_character();
    return model;
}

JointMap identity_map(const Skeleton& skeleton) {
    JointMap map;
    for (std::size_t j = 0; j < skeleton.size(); ++j) map.pairs.push_back({skeleton.name(j), skeleton.name(j)});
    return map;
}

std::vector<glm::mat4> world(const Skeleton& skeleton, const Clip& clip, float seconds) {
    Pose locals(skeleton);
    SamplingContext context(clip);
    EXPECT_TRUE((SamplingJob{&clip, seconds, Wrap::clamp, &context, skeleton.rest(), locals}.run()));
    std::vector<glm::mat4> models(skeleton.size());
    EXPECT_TRUE((LocalToModelJob{&skeleton, locals, models}.run()));
    return models;
}

glm::vec3 position(const std::vector<glm::mat4>& models, std::int32_t joint) { return glm::vec3(models[std::size_t(joint)][3]); }

float height(const Skeleton& skeleton) {
    std::vector<glm::mat4> models(skeleton.size());
    LocalToModelJob{&skeleton, skeleton.rest(), models}.run();
    float lo = 1e30f, hi = -1e30f;
    for (const glm::mat4& m : models) {
        lo = std::min(lo, m[3].y);
        hi = std::max(hi, m[3].y);
    }
    return hi - lo;
}

std::vector<float> times_of(const Clip& clip, int count) {
    std::vector<float> t;
    for (int k = 0; k <= count; ++k) t.push_back(clip.duration() * float(k) / float(count));
    return t;
}

// The demo skeleton with every rest translation scaled by s.
Skeleton scaled(const Skeleton& s, float factor) {
    std::vector<Transform> rest(s.rest().begin(), s.rest().end());
    for (Transform& t : rest) t.translation *= factor;
    return Skeleton(std::vector<std::string>(s.names().begin(), s.names().end()),
                    std::vector<std::int32_t>(s.parents().begin(), s.parents().end()), rest);
}

// The demo skeleton in another rest pose and with other bone axes: the arms out sideways
// (a T-pose against the demo's arms-down pose), the elbows and knees bent, the legs apart, and
// then every joint's frame turned by a random rotation (positions kept: each child's rest
// translation and rotation are given in the turned frame of its parent).
Skeleton t_posed_other_axes(const Skeleton& s) {
    std::vector<Transform> rest(s.rest().begin(), s.rest().end());
    auto turn = [&](const char* name, glm::vec3 axis, float degrees) {
        Transform& t = rest[std::size_t(s.find(name))];
        t.rotation = glm::angleAxis(glm::radians(degrees), glm::normalize(axis)) * t.rotation;
    };
    turn("l_upper_arm", {0, 0, 1}, 90.0f);
    turn("r_upper_arm", {0, 0, 1}, -90.0f);
    turn("l_forearm", {1, 0, 0}, -35.0f);
    turn("r_forearm", {1, 0, 0}, -25.0f);
    turn("l_thigh", {0, 0, 1}, 12.0f);
    turn("r_thigh", {0, 0, 1}, -12.0f);
    turn("l_shin", {1, 0, 0}, 20.0f);
    turn("r_toe", {1, 0, 0}, 30.0f);
    std::mt19937 random(17);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<glm::quat> axes(s.size());
    for (glm::quat& q : axes) q = glm::normalize(glm::quat(u(random), u(random), u(random), u(random)));
    for (std::size_t j = 0; j < s.size(); ++j) {
        const std::int32_t p = s.parent(j);
        const glm::quat parent_axes = p < 0 ? glm::quat(1, 0, 0, 0) : axes[std::size_t(p)];
        rest[j].translation = glm::inverse(parent_axes) * rest[j].translation;
        rest[j].rotation = glm::normalize(glm::inverse(parent_axes) * rest[j].rotation * axes[j]);
    }
    return Skeleton(std::vector<std::string>(s.names().begin(), s.names().end()),
                    std::vector<std::int32_t>(s.parents().begin(), s.parents().end()), rest);
}

Skeleton named(const std::vector<std::pair<std::string, std::string>>& joints) {
    std::vector<std::string> names;
    std::vector<std::int32_t> parents;
    for (const auto& [name, parent] : joints) {
        std::int32_t p = -1;
        for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == parent) p = std::int32_t(i);
        names.push_back(name);
        parents.push_back(p);
    }
    return Skeleton(names, parents, std::vector<Transform>(names.size()));
}

std::map<std::string, std::string> roles(const Skeleton& s) {
    const HumanoidJoints h = find_humanoid(s);
    std::map<std::string, std::string> r;
    for (std::size_t i = 0; i < humanoid_role_count; ++i)
        if (h.joints[i] >= 0) r[std::string(role_name(HumanoidRole(i)))] = s.name(std::size_t(h.joints[i]));
    return r;
}

void expect_error(const Skeleton& source, const Skeleton& target, const JointMap& map, const std::string& text) {
    try {
        Retargeter r(source, target, map);
        ADD_FAILURE() << "no error; expected one with: " << text;
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    }
}

}  // namespace

TEST(Retarget, OntoItsOwnSkeletonReproducesEveryClip) {
    const Skeleton& s = demo().skeleton;
    const float tolerance = 1e-5f * height(s);
    for (const JointMap& map : {identity_map(s), humanoid_map(s, s)}) {
        const Retargeter r(s, s, map);
        EXPECT_FLOAT_EQ(r.root_scale(), 1.0f);
        for (const Clip& clip : demo().clips) {
            const Clip copy = retarget_clip(r, clip);
            EXPECT_EQ(copy.name(), clip.name());
            EXPECT_FLOAT_EQ(copy.duration(), clip.duration());
            // Between keys as well as on them: the locals are the same, so is their interpolation.
            for (float t : times_of(clip, 97)) {
                const auto a = world(s, clip, t), b = world(s, copy, t);
                for (std::size_t j = 0; j < s.size(); ++j)
                    for (int c = 0; c < 4; ++c)
                        for (int k = 0; k < 3; ++k)
                            ASSERT_NEAR(a[j][c][k], b[j][c][k], c == 3 ? tolerance : 1e-5f)
                                << clip.name() << " t=" << t << " joint " << s.name(j) << " column " << c;
            }
        }
    }
}

TEST(Retarget, OntoAUniformlyScaledCopyEveryJointIsScaled) {
    const Skeleton& s = demo().skeleton;
    for (float factor : {1.7f, 0.01f}) {
        const Skeleton big = scaled(s, factor);
        const Retargeter r(s, big, humanoid_map(s, big));
        EXPECT_NEAR(r.root_scale(), factor, 1e-5f * factor);
        const float tolerance = 1e-5f * height(big);
        for (const Clip& clip : demo().clips) {
            const Clip copy = retarget_clip(r, clip);
            for (float t : times_of(clip, 61)) {
                const auto a = world(s, clip, t), b = world(big, copy, t);
                for (std::size_t j = 0; j < s.size(); ++j)
                    for (int k = 0; k < 3; ++k)
                        ASSERT_NEAR(factor * a[j][3][k], b[j][3][k], tolerance)
                            << "s=" << factor << " " << clip.name() << " t=" << t << " joint " << s.name(j);
            }
        }
    }
}

TEST(Retarget, OntoAnotherRestPoseAndOtherBoneAxesTheBonesPointTheSameWay) {
    const Skeleton& s = demo().skeleton;
    const Skeleton other = t_posed_other_axes(s);
    // The copy really stands differently: the left forearm points sideways, not down.
    {
        std::vector<glm::mat4> a(s.size()), b(s.size());
        LocalToModelJob{&s, s.rest(), a}.run();
        LocalToModelJob{&other, other.rest(), b}.run();
        const auto arm = s.find("l_forearm"), hand = s.find("l_hand");
        const glm::vec3 da = glm::normalize(position(a, hand) - position(a, arm));
        const glm::vec3 db = glm::normalize(position(b, hand) - position(b, arm));
        EXPECT_LT(glm::dot(da, db), 0.5f);
    }
    const JointMap map = humanoid_map(s, other);
    ASSERT_EQ(map.pairs.size(), 21u);  // every role of the demo's (it has no middle spine joint)
    const Retargeter r(s, other, map);
    // Each mapped joint's bone: to its mapped child, or to each of them (hips, chest).
    std::vector<std::pair<std::int32_t, std::int32_t>> bones;
    for (std::size_t j = 0; j < s.size(); ++j) {
        if (r.kind(j) == Retargeter::Kind::unmapped) continue;
        for (std::int32_t a = s.parent(j); a >= 0; a = s.parent(std::size_t(a)))
            if (r.kind(std::size_t(a)) != Retargeter::Kind::unmapped) {
                bones.push_back({a, std::int32_t(j)});
                break;
            }
    }
    ASSERT_EQ(bones.size(), 20u);
    for (const Clip& clip : demo().clips) {
        const Clip copy = retarget_clip(r, clip);
        for (float t : times_of(clip, 61)) {
            const auto a = world(s, clip, t), b = world(other, copy, t);
            for (const auto& [from, to] : bones) {
                const glm::vec3 da = glm::normalize(position(a, to) - position(a, from));
                const glm::vec3 db = glm::normalize(position(b, to) - position(b, from));
                ASSERT_LT(std::acos(std::min(1.0, double(glm::dot(da, db)))), 1e-3)
                    << clip.name() << " t=" << t << " bone " << s.name(std::size_t(from)) << " -> " << s.name(std::size_t(to));
            }
        }
    }
}

TEST(Retarget, RunTimeJobMatchesTheOfflineClipOnKeysAndCloselyBetween) {
    const Skeleton& s = demo().skeleton;
    const Skeleton big = scaled(t_posed_other_axes(s), 1.3f);
    const Retargeter r(s, big, humanoid_map(s, big));
    const Clip& walk = demo().clips[0];
    const Clip offline = retarget_clip(r, walk);
    RetargetContext context(r);
    SamplingContext sampling(walk);
    Pose source(s), live(big);
    const float h = height(big);
    const auto keys = walk.rotation(std::size_t(s.find("l_thigh"))).times;
    ASSERT_GT(keys.size(), 20u);
    for (std::size_t k = 0; k < keys.size(); ++k) {
        // On the walk's keys, then halfway to the next one.
        for (int half = 0; half < 2; ++half) {
            if (half && k + 1 == keys.size()) continue;
            const float t = half ? 0.5f * (keys[k] + keys[k + 1]) : keys[k];
            SamplingJob{&walk, t, Wrap::clamp, &sampling, s.rest(), source}.run();
            ASSERT_TRUE((RetargetJob{&r, &context, source, live}.run()));
            std::vector<glm::mat4> a(big.size());
            LocalToModelJob{&big, live, a}.run();
            const auto b = world(big, offline, t);
            for (std::size_t j = 0; j < big.size(); ++j)
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(a[j][3][c], b[j][3][c], (half ? 2e-3f : 1e-5f) * h) << "t=" << t << " " << big.name(j);
        }
    }
}

TEST(Retarget, JobRefusesWrongSizesAndAnUnboundContext) {
    const Skeleton& s = demo().skeleton;
    const Retargeter r(s, s, identity_map(s));
    RetargetContext context(r), unbound;
    Pose in(s), out(s), short_pose(3);
    EXPECT_TRUE((RetargetJob{&r, &context, in, out}.validate()));
    EXPECT_FALSE((RetargetJob{&r, &unbound, in, out}.run()));
    EXPECT_FALSE((RetargetJob{&r, &context, short_pose, out}.run()));
    EXPECT_FALSE((RetargetJob{&r, &context, in, short_pose}.run()));
    EXPECT_FALSE((RetargetJob{nullptr, &context, in, out}.run()));
    const Retargeter other(s, s, humanoid_map(s, s));
    EXPECT_FALSE((RetargetJob{&other, &context, in, out}.run()));
}

TEST(Retarget, TheClipCarriesTheFloatTracksAndTracksOnlyMappedJoints) {
    const Skeleton& s = demo().skeleton;
    const Retargeter r(s, s, humanoid_map(s, s));
    const Clip& walk = demo().clips[0];
    const Clip copy = retarget_clip(r, walk, {"walk on the copy", 0.0f});
    EXPECT_EQ(copy.name(), "walk on the copy");
    ASSERT_EQ(copy.float_tracks().size(), walk.float_tracks().size());
    EXPECT_NE(copy.find_float_track("left_foot_contact"), nullptr);
    const auto root = std::size_t(s.find("root"));
    EXPECT_EQ(r.kind(root), Retargeter::Kind::unmapped);
    EXPECT_EQ(copy.rotation(root).size(), 0u);
    EXPECT_EQ(r.kind(std::size_t(s.find("hips"))), Retargeter::Kind::root);
    EXPECT_GT(copy.translation(std::size_t(s.find("hips"))).size(), 0u);
    EXPECT_EQ(copy.translation(std::size_t(s.find("l_hand"))).size(), 0u);
    // A fixed rate instead of the source's keys.
    const Clip resampled = retarget_clip(r, walk, {"", 10.0f});
    EXPECT_EQ(resampled.rotation(std::size_t(s.find("l_thigh"))).size(), 11u);
    // A clip of another skeleton.
    const Clip wrong("wrong", 1.0f, 3);
    EXPECT_THROW(retarget_clip(r, wrong), Error);
}

TEST(HumanoidMap, FindsTheRolesOfTheCommonNamingFamilies) {
    // CMU BVH (cgspeed): LeftShoulder is the clavicle above LeftArm; zero-length LowerBack, Neck.
    const Skeleton cmu = named({{"Hips", ""}, {"LHipJoint", "Hips"}, {"LeftUpLeg", "LHipJoint"}, {"LeftLeg", "LeftUpLeg"},
                                {"LeftFoot", "LeftLeg"}, {"LeftToeBase", "LeftFoot"}, {"RHipJoint", "Hips"},
                                {"RightUpLeg", "RHipJoint"}, {"RightLeg", "RightUpLeg"}, {"RightFoot", "RightLeg"},
                                {"RightToeBase", "RightFoot"}, {"LowerBack", "Hips"}, {"Spine", "LowerBack"},
                                {"Spine1", "Spine"}, {"Neck", "Spine1"}, {"Neck1", "Neck"}, {"Head", "Neck1"},
                                {"LeftShoulder", "Spine1"}, {"LeftArm", "LeftShoulder"}, {"LeftForeArm", "LeftArm"},
                                {"LeftHand", "LeftForeArm"}, {"LeftFingerBase", "LeftHand"}, {"LThumb", "LeftHand"},
                                {"RightShoulder", "Spine1"}, {"RightArm", "RightShoulder"}, {"RightForeArm", "RightArm"},
                                {"RightHand", "RightForeArm"}});
    auto r = roles(cmu);
    EXPECT_EQ(r["hips"], "Hips");
    EXPECT_EQ(r["spine"], "LowerBack");
    EXPECT_EQ(r["spine_middle"], "Spine");
    EXPECT_EQ(r["chest"], "Spine1");
    EXPECT_EQ(r["neck"], "Neck");
    EXPECT_EQ(r["head"], "Head");
    EXPECT_EQ(r["left_clavicle"], "LeftShoulder");
    EXPECT_EQ(r["left_upper_arm"], "LeftArm");
    EXPECT_EQ(r["right_hand"], "RightHand");
    EXPECT_EQ(r["left_upper_leg"], "LeftUpLeg");
    EXPECT_EQ(r["right_lower_leg"], "RightLeg");
    EXPECT_EQ(r["left_toe"], "LeftToeBase");
    EXPECT_EQ(r.size(), humanoid_role_count);

    // Biovision (Boxing_Toes.bvh): LeftShoulder is the upper arm below LeftCollar.
    const Skeleton biovision = named({{"Hips", ""}, {"Ab", "Hips"}, {"Chest", "Ab"}, {"Neck", "Chest"}, {"Head", "Neck"},
                                      {"LeftCollar", "Chest"}, {"LeftShoulder", "LeftCollar"}, {"LeftElbow", "LeftShoulder"},
                                      {"LeftWrist", "LeftElbow"}, {"RightCollar", "Chest"}, {"RightShoulder", "RightCollar"},
                                      {"RightElbow", "RightShoulder"}, {"RightWrist", "RightElbow"}, {"LeftHip", "Hips"},
                                      {"LeftKnee", "LeftHip"}, {"LeftAnkle", "LeftKnee"}, {"LeftToes", "LeftAnkle"},
                                      {"RightHip", "Hips"}, {"RightKnee", "RightHip"}, {"RightAnkle", "RightKnee"},
                                      {"RightToes", "RightAnkle"}});
    r = roles(biovision);
    EXPECT_EQ(r["left_clavicle"], "LeftCollar");
    EXPECT_EQ(r["left_upper_arm"], "LeftShoulder");
    EXPECT_EQ(r["left_forearm"], "LeftElbow");
    EXPECT_EQ(r["left_hand"], "LeftWrist");
    EXPECT_EQ(r["right_upper_leg"], "RightHip");
    EXPECT_EQ(r["right_foot"], "RightAnkle");
    EXPECT_EQ(r["spine"], "Ab");
    EXPECT_EQ(r["chest"], "Chest");
    EXPECT_EQ(r.count("spine_middle"), 0u);

    // Mixamo, with its fingers and end joints.
    const Skeleton mixamo = named(
        {{"mixamorig:Hips", ""}, {"mixamorig:Spine", "mixamorig:Hips"}, {"mixamorig:Spine1", "mixamorig:Spine"},
         {"mixamorig:Spine2", "mixamorig:Spine1"}, {"mixamorig:Neck", "mixamorig:Spine2"}, {"mixamorig:Head", "mixamorig:Neck"},
         {"mixamorig:HeadTop_End", "mixamorig:Head"}, {"mixamorig:LeftShoulder", "mixamorig:Spine2"},
         {"mixamorig:LeftArm", "mixamorig:LeftShoulder"}, {"mixamorig:LeftForeArm", "mixamorig:LeftArm"},
         {"mixamorig:LeftHand", "mixamorig:LeftForeArm"}, {"mixamorig:LeftHandThumb1", "mixamorig:LeftHand"},
         {"mixamorig:LeftHandIndex1", "mixamorig:LeftHand"}, {"mixamorig:RightShoulder", "mixamorig:Spine2"},
         {"mixamorig:RightArm", "mixamorig:RightShoulder"}, {"mixamorig:RightForeArm", "mixamorig:RightArm"},
         {"mixamorig:RightHand", "mixamorig:RightForeArm"}, {"mixamorig:LeftUpLeg", "mixamorig:Hips"},
         {"mixamorig:LeftLeg", "mixamorig:LeftUpLeg"}, {"mixamorig:LeftFoot", "mixamorig:LeftLeg"},
         {"mixamorig:LeftToeBase", "mixamorig:LeftFoot"}, {"mixamorig:LeftToe_End", "mixamorig:LeftToeBase"},
         {"mixamorig:RightUpLeg", "mixamorig:Hips"}, {"mixamorig:RightLeg", "mixamorig:RightUpLeg"},
         {"mixamorig:RightFoot", "mixamorig:RightLeg"}, {"mixamorig:RightToeBase", "mixamorig:RightFoot"}});
    r = roles(mixamo);
    EXPECT_EQ(r["hips"], "mixamorig:Hips");
    EXPECT_EQ(r["spine"], "mixamorig:Spine");
    EXPECT_EQ(r["spine_middle"], "mixamorig:Spine1");
    EXPECT_EQ(r["chest"], "mixamorig:Spine2");
    EXPECT_EQ(r["head"], "mixamorig:Head");
    EXPECT_EQ(r["left_hand"], "mixamorig:LeftHand");
    EXPECT_EQ(r["left_clavicle"], "mixamorig:LeftShoulder");
    EXPECT_EQ(r["left_toe"], "mixamorig:LeftToeBase");
    EXPECT_EQ(r.size(), humanoid_role_count);

    // Biped-like (BCN_Epileptic.X): sides as a suffix, no joint called head, pelvis roots.
    const Skeleton biped = named(
        {{"Torso", ""}, {"B_Root_Pelvis_L", "Torso"}, {"B_LowerPelvis", "B_Root_Pelvis_L"}, {"B_Hip_Left", "B_LowerPelvis"},
         {"B_Knee_Left", "B_Hip_Left"}, {"B_Ankle_Left", "B_Knee_Left"}, {"B_Toe_Left", "B_Ankle_Left"},
         {"B_Hip_Right", "B_LowerPelvis"}, {"B_Knee_Right", "B_Hip_Right"}, {"B_Ankle_Right", "B_Knee_Right"},
         {"B_Toe_Right", "B_Ankle_Right"}, {"B_Root_Pelvis_T", "B_Root_Pelvis_L"}, {"B_Spine1", "B_Root_Pelvis_T"},
         {"B_Spine2", "B_Spine1"}, {"B_Spine3", "B_Spine2"}, {"B_Spine4", "B_Spine3"}, {"B_Clavicle_Left", "B_Spine4"},
         {"B_UpperArm_Left", "B_Clavicle_Left"}, {"B_ForeArm_Left", "B_UpperArm_Left"}, {"B_Hand_Left", "B_ForeArm_Left"},
         {"B_Finger1_Left", "B_Hand_Left"}, {"B_Clavicle_Right", "B_Spine4"}, {"B_UpperArm_Right", "B_Clavicle_Right"},
         {"B_ForeArm_Right", "B_UpperArm_Right"}, {"B_Hand_Right", "B_ForeArm_Right"}, {"B_Root_Neck_T", "B_Spine4"},
         {"B_Root_Neck_H", "B_Root_Neck_T"}, {"B_Neck", "B_Root_Neck_H"}, {"B_Jaw", "B_Neck"}, {"Head", ""}});
    r = roles(biped);
    EXPECT_EQ(r["hips"], "B_Root_Pelvis_L");
    EXPECT_EQ(r["spine"], "B_Root_Pelvis_T");
    EXPECT_EQ(r["spine_middle"], "B_Spine2");
    EXPECT_EQ(r["chest"], "B_Spine4");
    EXPECT_EQ(r["neck"], "B_Root_Neck_T");
    EXPECT_EQ(r["head"], "B_Neck");  // the mesh node called Head hangs from no spine
    EXPECT_EQ(r["left_upper_leg"], "B_Hip_Left");
    EXPECT_EQ(r["right_forearm"], "B_ForeArm_Right");
    EXPECT_EQ(r.size(), humanoid_role_count);

    // Unreal-like and 3ds Max Biped names.
    const Skeleton unreal = named({{"pelvis", ""}, {"spine_01", "pelvis"}, {"spine_02", "spine_01"}, {"clavicle_l", "spine_02"},
                                   {"upperarm_l", "clavicle_l"}, {"upperarm_twist_01_l", "upperarm_l"},
                                   {"lowerarm_l", "upperarm_l"}, {"hand_l", "lowerarm_l"}, {"clavicle_r", "spine_02"},
                                   {"upperarm_r", "clavicle_r"}, {"lowerarm_r", "upperarm_r"}, {"hand_r", "lowerarm_r"},
                                   {"neck_01", "spine_02"}, {"head", "neck_01"}, {"thigh_l", "pelvis"}, {"calf_l", "thigh_l"},
                                   {"foot_l", "calf_l"}, {"ball_l", "foot_l"}, {"thigh_r", "pelvis"}, {"calf_r", "thigh_r"},
                                   {"foot_r", "calf_r"}, {"ball_r", "foot_r"}});
    r = roles(unreal);
    EXPECT_EQ(r["hips"], "pelvis");
    EXPECT_EQ(r["left_upper_arm"], "upperarm_l");
    EXPECT_EQ(r["left_forearm"], "lowerarm_l");
    EXPECT_EQ(r["right_lower_leg"], "calf_r");
    EXPECT_EQ(r["left_toe"], "ball_l");
    const Skeleton max_biped = named({{"Bip01", ""}, {"Bip01 Pelvis", "Bip01"}, {"Bip01 Spine", "Bip01 Pelvis"},
                                      {"Bip01 L Thigh", "Bip01 Pelvis"}, {"Bip01 L Calf", "Bip01 L Thigh"},
                                      {"Bip01 L Foot", "Bip01 L Calf"}, {"Bip01 R Thigh", "Bip01 Pelvis"},
                                      {"Bip01 R Calf", "Bip01 R Thigh"}, {"Bip01 R Foot", "Bip01 R Calf"},
                                      {"Bip01 Neck", "Bip01 Spine"}, {"Bip01 L Clavicle", "Bip01 Neck"},
                                      {"Bip01 L UpperArm", "Bip01 L Clavicle"}, {"Bip01 L Forearm", "Bip01 L UpperArm"},
                                      {"Bip01 L Hand", "Bip01 L Forearm"}, {"Bip01 R Clavicle", "Bip01 Neck"},
                                      {"Bip01 R UpperArm", "Bip01 R Clavicle"}, {"Bip01 R Forearm", "Bip01 R UpperArm"},
                                      {"Bip01 R Hand", "Bip01 R Forearm"}, {"Bip01 Head", "Bip01 Neck"}});
    r = roles(max_biped);
    EXPECT_EQ(r["hips"], "Bip01 Pelvis");
    EXPECT_EQ(r["left_upper_leg"], "Bip01 L Thigh");
    EXPECT_EQ(r["right_clavicle"], "Bip01 R Clavicle");
    EXPECT_EQ(r["left_hand"], "Bip01 L Hand");
    EXPECT_EQ(r["head"], "Bip01 Head");

    // The demo character.
    r = roles(demo().skeleton);
    EXPECT_EQ(r["left_clavicle"], "l_shoulder");
    EXPECT_EQ(r["left_upper_arm"], "l_upper_arm");
    EXPECT_EQ(r["left_upper_leg"], "l_thigh");
    EXPECT_EQ(r["right_toe"], "r_toe");
    EXPECT_EQ(r.size(), humanoid_role_count - 1);  // no middle spine joint
}

TEST(HumanoidMap, ReportsWhatItPairedAndWhatItLeftOut) {
    const Skeleton& s = demo().skeleton;
    const Skeleton fingers = named({{"Hips", ""}, {"Spine", "Hips"}, {"Chest", "Spine"}, {"LeftShoulder", "Chest"},
                                    {"LeftArm", "LeftShoulder"}, {"LeftForeArm", "LeftArm"}, {"LeftHand", "LeftForeArm"},
                                    {"LeftHandThumb1", "LeftHand"}, {"LeftForeArmRoll", "LeftForeArm"}});
    MapReport report;
    const JointMap map = humanoid_map(s, fingers, &report);
    EXPECT_EQ(map.pairs.size(), 7u);  // hips, spine, chest, and the left arm
    EXPECT_EQ(report.matched.size(), 7u);
    EXPECT_EQ(report.unmatched_target, (std::vector<std::string>{"LeftHandThumb1", "LeftForeArmRoll"}));
    EXPECT_NE(std::find(report.unmatched_source.begin(), report.unmatched_source.end(), "root"), report.unmatched_source.end());
    EXPECT_NE(std::find(report.missing_in_target.begin(), report.missing_in_target.end(), HumanoidRole::right_hand),
              report.missing_in_target.end());
    const std::string text = report.text();
    EXPECT_NE(text.find("left_forearm"), std::string::npos) << text;
    EXPECT_NE(text.find("l_forearm -> LeftForeArm"), std::string::npos) << text;
    EXPECT_NE(text.find("LeftHandThumb1"), std::string::npos) << text;
    // Fingers and twist joints follow their parent: they keep their rest local transform.
    const Retargeter r(s, fingers, map);
    EXPECT_EQ(r.kind(std::size_t(fingers.find("LeftHandThumb1"))), Retargeter::Kind::unmapped);
    RetargetContext context(r);
    Pose in(s), out(fingers);
    SamplingContext sampling(demo().clips[2]);
    SamplingJob{&demo().clips[2], 0.4f, Wrap::loop, &sampling, s.rest(), in}.run();
    ASSERT_TRUE((RetargetJob{&r, &context, in, out}.run()));
    for (const char* name : {"LeftHandThumb1", "LeftForeArmRoll"}) {
        const auto j = std::size_t(fingers.find(name));
        EXPECT_EQ(out.joints[j].rotation, fingers.rest()[j].rotation);
        EXPECT_EQ(out.joints[j].translation, fingers.rest()[j].translation);
    }
}

TEST(Retarget, BadMapsAreOneLineErrors) {
    const Skeleton& s = demo().skeleton;
    const Skeleton t = scaled(s, 2.0f);
    expect_error(s, t, {{{"hips", "hips"}, {"nope", "spine"}}}, "the map names source joint 'nope', which the source skeleton does not have");
    expect_error(s, t, {{{"hips", "hips"}, {"spine", "nope"}}}, "the map names target joint 'nope', which the target skeleton does not have");
    expect_error(s, t, {{{"l_thigh", "l_thigh"}, {"spine", "spine"}}},
                 "the map leaves the root unmapped: source joints 'spine' and 'l_thigh' have no mapped ancestor in common (map 'hips')");
    expect_error(s, t, {{{"hips", "hips"}, {"l_upper_arm", "l_forearm"}, {"l_forearm", "l_forearm"}}},
                 "source joints 'l_upper_arm' and 'l_forearm' both map to target joint 'l_forearm'");
    expect_error(s, t, {{{"hips", "hips"}, {"spine", "spine"}, {"spine", "chest"}}}, "source joint 'spine' is mapped twice");
    expect_error(s, t, {}, "the map pairs no joints");
    // The target's hierarchy must follow the source's: a thigh under the arm will not do.
    expect_error(s, t, {{{"hips", "hips"}, {"l_upper_arm", "l_upper_arm"}, {"l_thigh", "l_hand"}}},
                 "the hierarchies differ: source 'l_thigh' hangs under 'hips', but its target 'l_hand' under 'l_upper_arm'");
    expect_error(s, t, {{{"hips", "spine"}, {"spine", "hips"}}}, "is not above every mapped target joint");
}
