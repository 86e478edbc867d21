// The built-in humanoid map: roles found by naming rule, checked against the skeleton's structure.
#include <sinew/animation/retarget.hpp>

#include <algorithm>
#include <cctype>
#include <initializer_list>

namespace sinew::animation {

namespace {

constexpr std::string_view role_names[humanoid_role_count] = {
    "hips", "spine", "spine_middle", "chest", "neck", "head",
    "left_clavicle", "left_upper_arm", "left_forearm", "left_hand",
    "right_clavicle", "right_upper_arm", "right_forearm", "right_hand",
    "left_upper_leg", "left_lower_leg", "left_foot", "left_toe",
    "right_upper_leg", "right_lower_leg", "right_foot", "right_toe",
};

enum class Side : std::uint8_t { none, left, right };

struct NameInfo {
    Side side = Side::none;
    std::string core;       // the words that are left, lower case, digits dropped
    bool excluded = false;  // fingers, twist and roll joints, end sites
};

bool is_upper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool is_lower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool is_alnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

bool one_of(std::string_view word, std::initializer_list<std::string_view> words) {
    return std::find(words.begin(), words.end(), word) != words.end();
}

// "mixamorig:LeftUpLeg" -> left, "upleg"; "B_UpperArm_Left" -> left, "upperarm";
// "LHipJoint" -> left, "hipjoint"; "Bip01 R Forearm" -> right, "forearm".
NameInfo parse_name(std::string_view name) {
    if (const auto colon = name.rfind(':'); colon != std::string_view::npos) name.remove_prefix(colon + 1);
    std::vector<std::string> words;
    std::string word;
    auto flush = [&] {
        if (!word.empty()) words.push_back(word);
        word.clear();
    };
    for (std::size_t i = 0; i < name.size(); ++i) {
        const char c = name[i];
        if (!is_alnum(c)) {
            flush();
            continue;
        }
        if (!word.empty()) {
            const char previous = name[i - 1];
            const bool case_change = is_upper(c) && (is_lower(previous) || is_digit(previous));
            // "LHip": a capital that starts a capitalised word after another capital.
            const bool acronym_end = is_upper(c) && is_upper(previous) && i + 1 < name.size() && is_lower(name[i + 1]);
            const bool digit_change = is_digit(c) != is_digit(previous);
            if (case_change || acronym_end || digit_change) flush();
        }
        word += char(std::tolower(static_cast<unsigned char>(c)));
    }
    flush();

    NameInfo info;
    std::size_t first = 0;
    // Rig prefixes: Bip01, B_, DEF-, ORG-, Character1_ ...
    while (first < words.size() &&
           (one_of(words[first], {"bip", "b", "def", "org", "mch", "drv", "jnt", "bn", "bone", "character", "char",
                                  "rig", "sk", "skel", "cc", "base"}) ||
            is_digit(words[first][0])))
        ++first;
    for (std::size_t i = first; i < words.size(); ++i) {
        const std::string& w = words[i];
        if (is_digit(w[0])) continue;
        if (info.side == Side::none && one_of(w, {"left", "l", "lft"})) {
            info.side = Side::left;
            continue;
        }
        if (info.side == Side::none && one_of(w, {"right", "r", "rt", "rgt"})) {
            info.side = Side::right;
            continue;
        }
        if (one_of(w, {"thumb", "index", "middle", "ring", "pinky", "pinkie", "little", "finger", "fingers", "twist",
                       "roll", "end", "nub", "site", "tip", "endsite", "top", "metacarpal"}) ||
            w.starts_with("finger") || w.starts_with("thumb"))
            info.excluded = true;
        info.core += w;
    }
    return info;
}

bool core_in(const NameInfo& info, std::initializer_list<std::string_view> cores) {
    return !info.excluded && one_of(info.core, cores);
}

struct Finder {
    const Skeleton& skeleton;
    std::vector<NameInfo> info;
    std::vector<int> depth;

    explicit Finder(const Skeleton& s) : skeleton(s), depth(s.depths()) {
        info.reserve(s.size());
        for (std::size_t j = 0; j < s.size(); ++j) info.push_back(parse_name(s.name(j)));
    }

    std::int32_t parent(std::int32_t j) const { return j < 0 ? -1 : skeleton.parent(std::size_t(j)); }

    bool is_ancestor(std::int32_t ancestor, std::int32_t j) const {
        for (j = parent(j); j >= 0; j = parent(j))
            if (j == ancestor) return true;
        return false;
    }

    std::int32_t common_ancestor(std::int32_t a, std::int32_t b) const {
        if (a < 0) return b;
        if (b < 0) return a;
        while (a != b) {
            if (a > b) a = parent(a);
            else b = parent(b);
            if (a < 0 || b < 0) return -1;
        }
        return a;
    }

    // The shallowest joint of that side whose core is one of `cores`.
    std::int32_t shallowest(Side side, std::initializer_list<std::string_view> cores) const {
        std::int32_t best = -1;
        for (std::size_t j = 0; j < info.size(); ++j)
            if (info[j].side == side && core_in(info[j], cores) && (best < 0 || depth[j] < depth[std::size_t(best)]))
                best = std::int32_t(j);
        return best;
    }

    // The nearest ancestor of `j` (up to `steps` up) on the same side with one of `cores`;
    // else, with `fallback`, j's parent when it is on that side and not a finger or twist joint.
    std::int32_t up(std::int32_t j, Side side, std::initializer_list<std::string_view> cores, int steps,
                    bool fallback) const {
        if (j < 0) return -1;
        std::int32_t a = parent(j);
        for (int k = 0; k < steps && a >= 0; ++k, a = parent(a))
            if (info[std::size_t(a)].side == side && core_in(info[std::size_t(a)], cores)) return a;
        const std::int32_t p = parent(j);
        if (fallback && p >= 0 && info[std::size_t(p)].side == side && !info[std::size_t(p)].excluded) return p;
        return -1;
    }

    // The shallowest descendant of `j` (at most `levels` below) with one of `cores`.
    std::int32_t down(std::int32_t j, std::initializer_list<std::string_view> cores, int levels) const {
        if (j < 0) return -1;
        std::int32_t best = -1;
        for (std::size_t c = std::size_t(j) + 1; c < info.size(); ++c) {
            if (!is_ancestor(j, std::int32_t(c)) || depth[c] - depth[std::size_t(j)] > levels) continue;
            if (core_in(info[c], cores) && (best < 0 || depth[c] < depth[std::size_t(best)])) best = std::int32_t(c);
        }
        return best;
    }
};

}  // namespace

std::string_view role_name(HumanoidRole role) {
    return role < HumanoidRole::count ? role_names[std::size_t(role)] : std::string_view("none");
}

HumanoidJoints find_humanoid(const Skeleton& skeleton) {
    HumanoidJoints h;
    h.joints.fill(-1);
    if (skeleton.empty()) return h;
    const Finder f(skeleton);
    auto set = [&](HumanoidRole role, std::int32_t joint) { h.joints[std::size_t(role)] = joint; };
    using R = HumanoidRole;

    std::int32_t arm_top[2] = {-1, -1}, upper_leg[2] = {-1, -1};
    for (int s = 0; s < 2; ++s) {
        const Side side = s == 0 ? Side::left : Side::right;
        const int o = s == 0 ? 0 : 4;  // right roles follow the left ones
        const std::int32_t hand = f.shallowest(side, {"hand", "wrist"});
        const std::int32_t forearm = f.up(hand, side, {"forearm", "elbow", "lowerarm", "lowarm", "forarm"}, 3, true);
        const std::int32_t upper = f.up(forearm, side, {"arm", "upperarm", "uparm", "shoulder"}, 3, true);
        const std::int32_t clavicle = f.up(upper, side, {"shoulder", "collar", "clavicle", "collarbone"}, 2, false);
        set(R(std::size_t(R::left_clavicle) + o), clavicle);
        set(R(std::size_t(R::left_upper_arm) + o), upper);
        set(R(std::size_t(R::left_forearm) + o), forearm);
        set(R(std::size_t(R::left_hand) + o), hand);
        arm_top[s] = clavicle >= 0 ? clavicle : upper;

        const std::int32_t foot = f.shallowest(side, {"foot", "ankle"});
        const std::int32_t lower = f.up(foot, side, {"leg", "knee", "shin", "calf", "lowerleg", "lowleg", "crus"}, 3, true);
        const std::int32_t thigh = f.up(lower, side, {"upleg", "upperleg", "thigh", "hip", "leg", "uleg"}, 3, true);
        const std::int32_t toe = f.down(foot, {"toe", "toes", "toebase", "ball"}, 2);
        set(R(std::size_t(R::left_upper_leg) + o), thigh);
        set(R(std::size_t(R::left_lower_leg) + o), lower);
        set(R(std::size_t(R::left_foot) + o), foot);
        set(R(std::size_t(R::left_toe) + o), toe);
        upper_leg[s] = thigh;
    }

    // The chest carries the arms; without arms it is the neck's parent.
    std::int32_t chest = -1;
    if (arm_top[0] >= 0 && arm_top[1] >= 0) chest = f.common_ancestor(arm_top[0], arm_top[1]);
    else if (arm_top[0] >= 0 || arm_top[1] >= 0) chest = f.parent(std::max(arm_top[0], arm_top[1]));
    if (chest < 0) {
        std::int32_t neck = -1;
        for (std::size_t j = 0; j < f.info.size(); ++j)
            if (f.info[j].side == Side::none && !f.info[j].excluded && f.info[j].core.find("neck") != std::string::npos &&
                (neck < 0 || f.depth[j] < f.depth[std::size_t(neck)]))
                neck = std::int32_t(j);
        chest = f.parent(neck);
    }

    // Head and neck: below the chest, never in an arm.
    std::int32_t head = -1, neck = -1;
    if (chest >= 0) {
        auto below_chest = [&](std::size_t j) {
            if (!f.is_ancestor(chest, std::int32_t(j))) return false;
            for (std::int32_t top : arm_top)
                if (top >= 0 && (std::int32_t(j) == top || f.is_ancestor(top, std::int32_t(j)))) return false;
            return f.info[j].side == Side::none && !f.info[j].excluded;
        };
        for (std::size_t j = 0; j < f.info.size(); ++j)
            if (below_chest(j) && f.info[j].core == "head" && (head < 0 || f.depth[j] < f.depth[std::size_t(head)]))
                head = std::int32_t(j);
        auto is_neck = [&](std::size_t j) { return below_chest(j) && f.info[j].core.find("neck") != std::string::npos; };
        if (head < 0) {
            // No joint called head (BCN's B_Root_Neck_T > B_Root_Neck_H > B_Neck): the last neck.
            for (std::size_t j = 0; j < f.info.size(); ++j)
                if (is_neck(j) && (head < 0 || f.depth[j] > f.depth[std::size_t(head)]) &&
                    (head < 0 || f.is_ancestor(head, std::int32_t(j))))
                    head = std::int32_t(j);
        }
        for (std::int32_t a = f.parent(head); a >= 0 && a != chest; a = f.parent(a))
            if (is_neck(std::size_t(a))) neck = a;
    }

    std::int32_t hips = -1;
    if (upper_leg[0] >= 0 && upper_leg[1] >= 0) hips = f.common_ancestor(f.common_ancestor(upper_leg[0], upper_leg[1]), chest);
    if (hips < 0) {
        for (std::size_t j = 0; j < f.info.size(); ++j)
            if (core_in(f.info[j], {"hips", "hip", "pelvis"}) && f.info[j].side == Side::none &&
                (chest < 0 || f.is_ancestor(std::int32_t(j), chest)) && (hips < 0 || f.depth[j] < f.depth[std::size_t(hips)]))
                hips = std::int32_t(j);
    }
    if (hips == chest) chest = -1;
    set(R::hips, hips);

    // The spine: the joints from the hips (excluded) up to the chest (included).
    if (chest >= 0 && hips >= 0 && f.is_ancestor(hips, chest)) {
        for (std::int32_t j = chest; j != hips; j = f.parent(j)) h.spine.push_back(j);
        std::reverse(h.spine.begin(), h.spine.end());
        set(R::chest, h.spine.back());
        if (h.spine.size() >= 2) set(R::spine, h.spine.front());
        if (h.spine.size() >= 3) set(R::spine_middle, h.spine[h.spine.size() / 2]);
    }
    set(R::neck, neck);
    set(R::head, head);

    // A joint plays one role at most (the first one found here keeps it).
    for (std::size_t a = 0; a < humanoid_role_count; ++a)
        for (std::size_t b = a + 1; b < humanoid_role_count; ++b)
            if (h.joints[b] >= 0 && h.joints[b] == h.joints[a]) h.joints[b] = -1;
    return h;
}

JointMap humanoid_map(const Skeleton& source, const Skeleton& target, MapReport* report) {
    const HumanoidJoints s = find_humanoid(source), t = find_humanoid(target);
    JointMap map;
    MapReport r;
    std::vector<bool> source_used(source.size(), false), target_used(target.size(), false);
    for (std::size_t i = 0; i < humanoid_role_count; ++i) {
        const auto role = HumanoidRole(i);
        const std::int32_t a = s.joints[i], b = t.joints[i];
        if (a >= 0 && b >= 0) {
            map.pairs.push_back({source.name(std::size_t(a)), target.name(std::size_t(b))});
            r.matched.push_back({role, source.name(std::size_t(a)), target.name(std::size_t(b))});
            source_used[std::size_t(a)] = target_used[std::size_t(b)] = true;
        } else if (a >= 0) {
            r.missing_in_target.push_back(role);
        } else if (b >= 0) {
            r.missing_in_source.push_back(role);
        }
    }
    for (std::size_t j = 0; j < source.size(); ++j)
        if (!source_used[j]) r.unmatched_source.push_back(source.name(j));
    for (std::size_t j = 0; j < target.size(); ++j)
        if (!target_used[j]) r.unmatched_target.push_back(target.name(j));
    if (report) *report = std::move(r);
    return map;
}

std::string MapReport::text() const {
    std::string out = "matched " + std::to_string(matched.size()) + " roles:\n";
    for (const Match& m : matched) {
        std::string line = "  " + std::string(role_name(m.role));
        line.resize(std::max<std::size_t>(line.size() + 1, 18), ' ');
        out += line + m.source + " -> " + m.target + "\n";
    }
    auto roles = [&](const char* what, const std::vector<HumanoidRole>& list) {
        if (list.empty()) return;
        out += what;
        for (std::size_t i = 0; i < list.size(); ++i) out += (i ? ", " : " ") + std::string(role_name(list[i]));
        out += "\n";
    };
    roles("roles the source lacks (the target's joints keep their rest pose):", missing_in_source);
    roles("roles the target lacks (the source's motion there is dropped):", missing_in_target);
    auto names = [&](const char* what, const std::vector<std::string>& list) {
        if (list.empty()) return;
        out += what + std::string(" (") + std::to_string(list.size()) + "):";
        for (std::size_t i = 0; i < list.size(); ++i) out += (i ? ", " : " ") + list[i];
        out += "\n";
    };
    names("source joints left out", unmatched_source);
    names("target joints left out, following their parent", unmatched_target);
    return out;
}

}  // namespace sinew::animation
