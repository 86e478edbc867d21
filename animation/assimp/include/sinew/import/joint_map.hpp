#pragma once
// Joint maps for retargeting as JSON files. The parsing lives here, beside the importer's other
// JSON (nlohmann-json), so sinew::animation stays GLM only: a game that ships its maps in its
// own format builds an animation::JointMap itself.
//
//   {"joints": {"Hips": "Torso", "LeftUpLeg": "B_Hip_Left", "LeftLeg": "B_Knee_Left", ...}}
//
// Keys are source joint names, values target joint names; nothing else is allowed at the top
// level, so a misspelt key is an error rather than a map that silently does nothing.
#include <sinew/animation/retarget.hpp>

#include <string>
#include <string_view>

namespace sinew::import {

// Throws sinew::Error "joint map PATH: what" for a file that cannot be read, text that is not
// JSON, a missing or non-object "joints", a value that is not a string, a repeated source name.
animation::JointMap read_joint_map(const std::string& path);
// The same for text in memory; `where` names it in errors.
animation::JointMap parse_joint_map(std::string_view text, const std::string& where = "joint map");
// The JSON form of a map, which read_joint_map reads back (e.g. the built-in map, to edit).
std::string joint_map_json(const animation::JointMap& map);

}  // namespace sinew::import
