#pragma once
// `--retarget SOURCE [--map MAP.json]` of `sinew render`, `view` and `pose`: the model plays a
// clip of another file (a BVH capture, another character), retargeted onto its own skeleton.
#include <sinew/animation/model.hpp>

#include <string>

namespace sinew::viewer {

struct RetargetRequest {
    std::string source;  // a model file with clips
    std::string map;     // a JSON joint map (import::read_joint_map); empty: the built-in humanoid map
    std::string clip;    // SOURCE's clip, by name or index; empty: its first
};

// Replaces target.clips with the one retargeted clip (it keeps SOURCE's clip name) and returns
// what to tell the user: the pairing (the built-in map's report), the root and the hip-height
// ratio. Throws sinew::Error with one line, "--retarget SOURCE: ..." or "--map MAP.json: ...",
// for a source without clips, a map naming joints that do not exist, a map leaving the root
// unmapped, two source joints on one target joint.
std::string retarget_model(animation::Model& target, const RetargetRequest& request);

}  // namespace sinew::viewer
