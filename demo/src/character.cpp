#include <sinew/demo/character.hpp>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

namespace sinew::demo {

using namespace animation;

namespace {

enum Joint : int {
    root, hips, spine, chest, neck, head,
    l_shoulder, l_upper_arm, l_forearm, l_hand,
    r_shoulder, r_upper_arm, r_forearm, r_hand,
    l_thigh, l_shin, l_foot, l_toe,
    r_thigh, r_shin, r_foot, r_toe,
    joint_count
};

struct JointSpec {
    const char* name;
    int parent;
    glm::vec3 offset;  // rest translation from the parent
};

// Arms hang at the sides; legs straight; the toes point forward (+Z).
constexpr std::array<JointSpec, joint_count> joint_specs = {{
    {"root", -1, {0, 0, 0}},
    {"hips", root, {0, 0.98f, 0}},
    {"spine", hips, {0, 0.14f, 0}},
    {"chest", spine, {0, 0.2f, 0}},
    {"neck", chest, {0, 0.2f, 0}},
    {"head", neck, {0, 0.1f, 0}},
    {"l_shoulder", chest, {0.07f, 0.14f, 0}},
    {"l_upper_arm", l_shoulder, {0.13f, 0, 0}},
    {"l_forearm", l_upper_arm, {0, -0.28f, 0}},
    {"l_hand", l_forearm, {0, -0.25f, 0}},
    {"r_shoulder", chest, {-0.07f, 0.14f, 0}},
    {"r_upper_arm", r_shoulder, {-0.13f, 0, 0}},
    {"r_forearm", r_upper_arm, {0, -0.28f, 0}},
    {"r_hand", r_forearm, {0, -0.25f, 0}},
    {"l_thigh", hips, {0.1f, -0.04f, 0}},
    {"l_shin", l_thigh, {0, -0.44f, 0}},
    {"l_foot", l_shin, {0, -0.42f, 0}},
    {"l_toe", l_foot, {0, -0.06f, 0.13f}},
    {"r_thigh", hips, {-0.1f, -0.04f, 0}},
    {"r_shin", r_thigh, {0, -0.44f, 0}},
    {"r_foot", r_shin, {0, -0.42f, 0}},
    {"r_toe", r_foot, {0, -0.06f, 0.13f}},
}};

glm::vec3 rest_position(int joint) {
    glm::vec3 p(0.0f);
    for (int j = joint; j >= 0; j = joint_specs[std::size_t(j)].parent) p += joint_specs[std::size_t(j)].offset;
    return p;
}

float smoothstep(float e0, float e1, float x) {
    const float t = glm::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// A capsule from a to b skinned to `joint`, blending into `next` towards b and into `previous`
// near a, so bends at both ends deform smoothly instead of tearing.
void add_capsule(SkinnedMesh& mesh, glm::vec3 a, glm::vec3 b, float radius_a, float radius_b, int joint,
                 int previous, int next) {
    constexpr int segments = 16, cap_rings = 4, body_rings = 8;
    const glm::vec3 axis = glm::normalize(b - a);
    const glm::vec3 helper = std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
    const glm::vec3 u = glm::normalize(glm::cross(helper, axis)), v = glm::cross(axis, u);
    const float length = glm::length(b - a);
    const auto first = std::uint32_t(mesh.positions.size());

    // Stations along the axis: a hemisphere at a, the body, a hemisphere at b.
    struct Station {
        float along;   // distance from a along the axis
        float radius;
        float t;       // 0..1 along the body, for the weights
    };
    // The poles' rings have radius exactly 0 (cos(pi/2) is not, in floats): their vertices
    // coincide, so the capsule is a closed surface (animation::encloses_volume).
    std::vector<Station> stations;
    for (int i = 0; i <= cap_rings; ++i) {
        const float angle = glm::half_pi<float>() * (1.0f - float(i) / cap_rings);
        stations.push_back({-radius_a * std::sin(angle), i == 0 ? 0.0f : radius_a * std::cos(angle), 0.0f});
    }
    for (int i = 1; i < body_rings; ++i) {
        const float t = float(i) / body_rings;
        stations.push_back({t * length, glm::mix(radius_a, radius_b, t), t});
    }
    for (int i = 0; i <= cap_rings; ++i) {
        const float angle = glm::half_pi<float>() * float(i) / cap_rings;
        stations.push_back({length + radius_b * std::sin(angle), i == cap_rings ? 0.0f : radius_b * std::cos(angle), 1.0f});
    }
    for (const auto& s : stations) {
        const float along = glm::clamp(s.along / length, 0.0f, 1.0f);
        float w_joint = 1.0f;
        float w_next = next >= 0 ? 0.5f * smoothstep(0.6f, 1.0f, along) : 0.0f;
        float w_previous = previous >= 0 ? 0.5f * (1.0f - smoothstep(0.0f, 0.4f, along)) : 0.0f;
        const float sum = w_joint + w_next + w_previous;
        w_joint /= sum;
        w_next /= sum;
        w_previous /= sum;
        for (int k = 0; k < segments; ++k) {
            const float phi = glm::two_pi<float>() * float(k) / segments;
            const glm::vec3 radial = std::cos(phi) * u + std::sin(phi) * v;
            mesh.positions.push_back(a + axis * s.along + radial * s.radius);
            mesh.normals.push_back(glm::vec3(0.0f));
            mesh.uvs.push_back({float(k) / segments, s.t});
            // Largest weight first, unused slots zero.
            std::array<std::pair<float, int>, 3> w = {{{w_joint, joint}, {w_next, next}, {w_previous, previous}}};
            std::sort(w.begin(), w.end(), [](auto& x, auto& y) { return x.first > y.first; });
            glm::u16vec4 slots(0);
            glm::vec4 weights(0.0f);
            for (int i = 0; i < 3; ++i) {
                if (w[std::size_t(i)].first <= 0.0f) continue;
                slots[i] = std::uint16_t(w[std::size_t(i)].second);
                weights[i] = w[std::size_t(i)].first;
            }
            mesh.joint_slots.push_back(slots);
            mesh.weights.push_back(weights);
        }
    }
    const auto rings = std::uint32_t(stations.size());
    for (std::uint32_t r = 0; r + 1 < rings; ++r) {
        for (std::uint32_t k = 0; k < std::uint32_t(segments); ++k) {
            const std::uint32_t k1 = (k + 1) % segments;
            const std::uint32_t i0 = first + r * segments + k, i1 = first + r * segments + k1;
            const std::uint32_t j0 = i0 + segments, j1 = i1 + segments;
            // Counter-clockwise seen from outside: the ring advances around the axis by u x v.
            mesh.indices.insert(mesh.indices.end(), {i0, i1, j1, i0, j1, j0});
        }
    }
    // Smooth normals from the faces of this capsule only.
    for (std::size_t i = mesh.indices.size() - (rings - 1) * segments * 6; i < mesh.indices.size(); i += 3) {
        const auto ia = mesh.indices[i], ib = mesh.indices[i + 1], ic = mesh.indices[i + 2];
        const glm::vec3 n = glm::cross(mesh.positions[ib] - mesh.positions[ia], mesh.positions[ic] - mesh.positions[ia]);
        mesh.normals[ia] += n;
        mesh.normals[ib] += n;
        mesh.normals[ic] += n;
    }
    for (std::size_t i = first; i < mesh.positions.size(); ++i) {
        const float len = glm::length(mesh.normals[i]);
        // The poles of the caps collapse to a point: their normal is the axis.
        mesh.normals[i] = len > 1e-12f ? mesh.normals[i] / len : (mesh.positions[i].y > 0 ? axis : -axis);
    }
}

glm::quat rotation(glm::vec3 axis, float degrees) { return glm::angleAxis(glm::radians(degrees), glm::normalize(axis)); }

using PoseFunction = std::function<void(float phase, std::array<glm::quat, joint_count>& r, glm::vec3& hips_offset)>;

// Samples a pose function at `rate` keys per second into linear tracks; rotation tracks only
// for joints the function moves, translation only for the hips.
Clip bake(const char* name, float duration, const PoseFunction& pose, float rate = 30.0f) {
    Clip clip(name, duration, joint_count);
    const int keys = int(std::lround(duration * rate)) + 1;
    const auto n = static_cast<std::size_t>(keys);
    std::vector<float> times(n);
    std::vector<std::array<glm::quat, joint_count>> rotations(n);
    std::vector<glm::vec3> hips_translation(n);
    for (int k = 0; k < keys; ++k) {
        times[std::size_t(k)] = duration * float(k) / float(keys - 1);
        auto& r = rotations[std::size_t(k)];
        r.fill(glm::quat(1, 0, 0, 0));
        glm::vec3 offset(0.0f);
        pose(glm::two_pi<float>() * float(k) / float(keys - 1), r, offset);
        hips_translation[std::size_t(k)] = joint_specs[hips].offset + offset;
    }
    for (int j = 0; j < joint_count; ++j) {
        std::vector<glm::quat> track(n);
        bool moves = false;
        for (int k = 0; k < keys; ++k) {
            track[std::size_t(k)] = rotations[std::size_t(k)][std::size_t(j)];
            moves = moves || std::abs(track[std::size_t(k)].w) < 0.999999f;
        }
        if (moves) clip.set_rotation(std::size_t(j), times, track);
    }
    clip.set_translation(hips, times, hips_translation);
    return clip;
}

// The walk's feet: each is down, flat, for half the cycle from its touchdown (the left at
// 0.05 s, the right at 0.55 s), moving back at the body's speed (stride / 2 in half a second),
// so with the walk's root motion (make_walk_motion) a foot that is down stays where it landed.
// In the swing it comes forward on a cubic whose ends keep that speed, lifted by up to 7 cm.
// Model space, the ankle's height and its Z.
constexpr float half_stride = 0.3487f;  // how far a foot moves back while down
constexpr float ankle_height = 0.08f;   // the ankle above the ground at rest (see joint_specs)

struct FootTarget {
    float y, z;
    float toe_down;  // degrees of toe-down pitch in the swing
};

FootTarget foot_path(float cycle, float touchdown) {
    const float u = cycle - touchdown - std::floor(cycle - touchdown);  // 0 at touchdown
    if (u < 0.5f) {
        const float s = u / 0.5f;
        return {ankle_height, half_stride * (0.5f - s), 0.0f};
    }
    const float v = (u - 0.5f) / 0.5f, v2 = v * v, v3 = v2 * v;
    // Hermite from -L/2 to +L/2 with dz/dv = -L at both ends (the stance's speed).
    const float z = (2 * v3 - 3 * v2 + 1) * -0.5f * half_stride + (v3 - 2 * v2 + v) * -half_stride +
                    (-2 * v3 + 3 * v2) * 0.5f * half_stride + (v3 - v2) * -half_stride;
    const float lift = std::sin(glm::pi<float>() * v);
    return {ankle_height + 0.07f * lift * lift, z, 12.0f * lift};
}

// A leg of the demo in its sagittal plane: thigh and knee angles (degrees about +X, a positive
// turn swings a hanging limb back) that put the ankle at (y, z) from a hip socket at (hip_y, 0),
// the knee bending forward; a target beyond reach straightens the leg toward it.
void leg_angles(float hip_y, float y, float z, float& thigh, float& knee) {
    constexpr float a = 0.44f, b = 0.42f;  // thigh and shin (joint_specs)
    const float dy = y - hip_y, dz = z;
    const float d = std::min(std::sqrt(dy * dy + dz * dz), 0.9999f * (a + b));
    const float line = std::atan2(-dz, -dy);  // the hip-to-ankle line's swing
    const float at_hip = std::acos(std::clamp((a * a + d * d - b * b) / (2 * a * d), -1.0f, 1.0f));
    const float at_knee = std::acos(std::clamp((a * a + b * b - d * d) / (2 * a * b), -1.0f, 1.0f));
    thigh = glm::degrees(line - at_hip);
    knee = glm::degrees(glm::pi<float>() - at_knee);
}

void walk(float p, std::array<glm::quat, joint_count>& r, glm::vec3& hips_offset) {
    const float cycle = p / glm::two_pi<float>();
    const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    // The hips lowest when both feet are down, highest over the standing foot (1.8 cm).
    hips_offset = {0.0f, -0.026f - 0.009f * std::cos(2.0f * glm::two_pi<float>() * (cycle - 0.05f)), 0.0f};
    const float hip_y = joint_specs[hips].offset.y + hips_offset.y + joint_specs[l_thigh].offset.y;
    const int thighs[] = {l_thigh, r_thigh}, shins[] = {l_shin, r_shin}, feet[] = {l_foot, r_foot};
    const float touchdowns[] = {0.05f, 0.55f};
    for (int i = 0; i < 2; ++i) {
        const FootTarget t = foot_path(cycle, touchdowns[i]);
        float thigh = 0.0f, knee = 0.0f;
        leg_angles(hip_y, t.y, t.z, thigh, knee);
        r[std::size_t(thighs[i])] = rotation(x, thigh);
        r[std::size_t(shins[i])] = rotation(x, knee);
        r[std::size_t(feet[i])] = rotation(x, t.toe_down - thigh - knee);  // flat while down
    }
    // Arms and chest against the legs: the left arm back when the left foot lands.
    const float s = std::cos(glm::two_pi<float>() * (cycle - 0.05f));
    r[l_upper_arm] = rotation(x, 22.0f * s) * rotation(z, 6.0f);
    r[r_upper_arm] = rotation(x, -22.0f * s) * rotation(z, -6.0f);
    r[l_forearm] = rotation(x, -18.0f - 10.0f * s);
    r[r_forearm] = rotation(x, -18.0f + 10.0f * s);
    r[chest] = rotation(y, 9.0f * s) * rotation(x, 4.0f);
    r[head] = rotation(y, -3.0f * s);
}

void idle(float p, std::array<glm::quat, joint_count>& r, glm::vec3& hips_offset) {
    const float s = std::sin(p);
    const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    r[spine] = rotation(x, 1.5f * s);
    r[chest] = rotation(x, -2.5f * s);
    r[neck] = rotation(x, 2.0f * std::sin(2.0f * p));
    r[head] = rotation(y, 25.0f * s);
    r[l_upper_arm] = rotation(z, 5.0f + 2.0f * s);
    r[r_upper_arm] = rotation(z, -5.0f - 2.0f * s);
    r[l_forearm] = rotation(x, -10.0f);
    r[r_forearm] = rotation(x, -10.0f);
    r[l_thigh] = rotation(z, 2.0f);
    r[r_thigh] = rotation(z, -2.0f);
    hips_offset = {0.0f, 0.008f * std::sin(2.0f * p), 0.0f};
}

void wave(float p, std::array<glm::quat, joint_count>& r, glm::vec3& hips_offset) {
    const glm::vec3 x(1, 0, 0), z(0, 0, 1);
    // The right arm (on -X) rises sideways by turning about -Z, the forearm swings.
    r[r_upper_arm] = rotation(z, -150.0f);
    r[r_forearm] = rotation(z, 25.0f * std::sin(2.0f * p)) * rotation(x, -15.0f);
    r[r_hand] = rotation(z, 10.0f * std::sin(2.0f * p));
    r[l_upper_arm] = rotation(z, 4.0f);
    r[head] = rotation(z, -6.0f);
    hips_offset = glm::vec3(0.0f);
}

}  // namespace

Model make_character() {
    std::vector<std::string> names;
    std::vector<std::int32_t> parents;
    std::vector<Transform> rest;
    std::vector<glm::mat4> inverse_bind;
    for (int j = 0; j < joint_count; ++j) {
        const auto& spec = joint_specs[std::size_t(j)];
        names.emplace_back(spec.name);
        parents.push_back(spec.parent);
        Transform t;
        t.translation = spec.offset;
        rest.push_back(t);
        glm::mat4 bind(1.0f);
        bind[3] = glm::vec4(rest_position(j), 1.0f);
        inverse_bind.push_back(glm::inverse(bind));
    }

    SkinnedMesh mesh;
    mesh.name = "demo_character";
    mesh.node = root;
    mesh.material = 0;
    const auto P = [](int j) { return rest_position(j); };
    // Torso and head.
    add_capsule(mesh, P(hips) + glm::vec3(0, -0.06f, 0), P(spine), 0.15f, 0.15f, hips, -1, spine);
    add_capsule(mesh, P(spine), P(chest), 0.15f, 0.17f, spine, hips, chest);
    add_capsule(mesh, P(chest), P(neck) - glm::vec3(0, 0.04f, 0), 0.17f, 0.13f, chest, spine, neck);
    add_capsule(mesh, P(neck) - glm::vec3(0, 0.04f, 0), P(head), 0.05f, 0.05f, neck, chest, head);
    add_capsule(mesh, P(head) + glm::vec3(0, 0.06f, 0), P(head) + glm::vec3(0, 0.14f, 0.01f), 0.1f, 0.09f, head, -1, -1);
    // Arms.
    for (int side = 0; side < 2; ++side) {
        const int shoulder = side == 0 ? l_shoulder : r_shoulder;
        const int upper = shoulder + 1, fore = shoulder + 2, hand = shoulder + 3;
        add_capsule(mesh, P(shoulder), P(upper), 0.06f, 0.058f, shoulder, chest, upper);
        add_capsule(mesh, P(upper), P(fore), 0.055f, 0.045f, upper, shoulder, fore);
        add_capsule(mesh, P(fore), P(hand), 0.045f, 0.035f, fore, upper, hand);
        add_capsule(mesh, P(hand), P(hand) + glm::vec3(0, -0.1f, 0.01f), 0.04f, 0.03f, hand, fore, -1);
    }
    // Legs.
    for (int side = 0; side < 2; ++side) {
        const int thigh = side == 0 ? l_thigh : r_thigh;
        const int shin = thigh + 1, foot = thigh + 2, toe = thigh + 3;
        add_capsule(mesh, P(thigh), P(shin), 0.085f, 0.06f, thigh, hips, shin);
        add_capsule(mesh, P(shin), P(foot), 0.06f, 0.045f, shin, thigh, foot);
        add_capsule(mesh, P(foot) + glm::vec3(0, 0, -0.04f), P(toe), 0.045f, 0.04f, foot, shin, toe);
        add_capsule(mesh, P(toe), P(toe) + glm::vec3(0, 0, 0.06f), 0.04f, 0.035f, toe, foot, -1);
    }
    for (int j = 0; j < joint_count; ++j) {
        mesh.joints.push_back(std::uint16_t(j));
        mesh.inverse_bind.push_back(inverse_bind[std::size_t(j)]);
    }

    Model model;
    model.source = "demo character";
    model.skeleton = Skeleton(std::move(names), std::move(parents), std::move(rest), std::move(inverse_bind));
    // 60 keys a second: a key at each touchdown and lift (0.05 s, 0.55 s), so the feet that are
    // down move back exactly as the walk's motion moves the body.
    model.clips.push_back(bake("walk", 1.0f, walk, 60.0f));
    // Footsteps: a foot's contact track is 1 from its touchdown (the ankle's lowest point, at
    // 0.047 s for the left foot and 0.547 s for the right, authored as 0.05 and 0.55) until the
    // other foot's. The rising edges are the footstep events.
    model.clips.back().add_float_track(
        FloatTrack("left_foot_contact", {0.0f, 0.05f, 0.55f}, {0.0f, 1.0f, 0.0f}, Interpolation::step));
    model.clips.back().add_float_track(
        FloatTrack("right_foot_contact", {0.0f, 0.05f, 0.55f}, {1.0f, 0.0f, 1.0f}, Interpolation::step));
    model.clips.push_back(bake("idle", 2.0f, idle));
    model.clips.push_back(bake("wave", 1.5f, wave));
    model.meshes.push_back(std::move(mesh));
    Material material;
    material.name = "skin";
    material.base_color = {0.85f, 0.62f, 0.45f, 1.0f};
    model.materials.push_back(material);
    return model;
}

std::vector<float> upper_body_mask(const Skeleton& skeleton) {
    std::vector<float> mask(skeleton.size(), 0.0f);
    for (const char* name : {"spine", "chest", "neck", "head", "l_shoulder", "l_upper_arm", "l_forearm", "l_hand",
                             "r_shoulder", "r_upper_arm", "r_forearm", "r_hand"}) {
        const auto j = skeleton.find(name);
        if (j >= 0) mask[std::size_t(j)] = 1.0f;
    }
    return mask;
}

MotionTrack make_walk_motion() {
    // The walk is in place: while a foot is down (the left from 0.05 s to 0.55 s, the right the
    // other half) its ankle moves back along -Z by half_stride at a constant speed, so the body
    // moves forward by twice that per loop, evenly, and a foot that is down stays put.
    constexpr float stride = 2.0f * half_stride;
    return MotionTrack("walk", 1.0f, {0.0f, 1.0f}, {glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, stride)}, {0.0f, 0.0f});
}

}  // namespace sinew::demo
