#include <sinew/animation/error.hpp>
#include <sinew/import/joint_map.hpp>

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>

namespace sinew::import {

using json = nlohmann::json;

animation::JointMap parse_joint_map(std::string_view text, const std::string& where) {
    // Duplicate keys are caught while parsing: nlohmann keeps the last one silently otherwise.
    std::set<std::string> seen;
    std::string duplicate;
    bool in_joints = false;
    const json::parser_callback_t callback = [&](int d, json::parse_event_t event, json& parsed) {
        if (event == json::parse_event_t::key) {
            if (d == 1) in_joints = parsed == "joints";
            else if (d == 2 && in_joints && !seen.insert(parsed.get<std::string>()).second && duplicate.empty())
                duplicate = parsed.get<std::string>();
        }
        return true;
    };
    json doc = json::parse(text.begin(), text.end(), callback, false);
    if (doc.is_discarded()) {
        // Parse again with exceptions for the position and reason.
        try {
            const json again = json::parse(text.begin(), text.end());
            (void)again;
        } catch (const json::exception& e) {
            throw Error(where + ": not JSON (" + e.what() + ")");
        }
        throw Error(where + ": not JSON");
    }
    if (!doc.is_object()) throw Error(where + ": the top level is not an object {\"joints\": {...}}");
    for (const auto& [key, value] : doc.items())
        if (key != "joints") throw Error(where + ": unknown key '" + key + "' (a map has only \"joints\")");
    const auto joints = doc.find("joints");
    if (joints == doc.end()) throw Error(where + ": no \"joints\" object (source name -> target name)");
    if (!joints->is_object()) throw Error(where + ": \"joints\" is not an object (source name -> target name)");
    if (!duplicate.empty()) throw Error(where + ": source joint '" + duplicate + "' is mapped twice");
    animation::JointMap map;
    for (const auto& [key, value] : joints->items()) {
        if (!value.is_string()) throw Error(where + ": the target of '" + key + "' is not a string");
        map.pairs.push_back({key, value.get<std::string>()});
    }
    return map;
}

animation::JointMap read_joint_map(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("joint map " + path + ": cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw Error("joint map " + path + ": reading failed");
    return parse_joint_map(text.str(), "joint map " + path);
}

std::string joint_map_json(const animation::JointMap& map) {
    std::string out = "{\"joints\": {";
    for (std::size_t i = 0; i < map.pairs.size(); ++i)
        out += std::string(i ? ",\n  " : "\n  ") + json(map.pairs[i].source).dump() + ": " + json(map.pairs[i].target).dump();
    return out + "\n}}\n";
}

}  // namespace sinew::import
