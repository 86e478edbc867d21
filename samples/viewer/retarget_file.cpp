#include "retarget_file.hpp"

#include "../common/framing.hpp"
#include "model_file.hpp"

#include <sinew/animation/error.hpp>
#include <sinew/animation/retarget.hpp>
#include <sinew/import/joint_map.hpp>

#include <cstdio>

namespace sinew::viewer {

namespace {

std::string without_prefix(const std::string& message) {
    const std::string prefix = "retarget: ";
    return message.starts_with(prefix) ? message.substr(prefix.size()) : message;
}

}  // namespace

std::string retarget_model(animation::Model& target, const RetargetRequest& request) {
    const std::string where = "--retarget " + request.source;
    // The map first: a broken file is refused before the source is read.
    animation::JointMap map;
    if (!request.map.empty()) {
        try {
            map = import::read_joint_map(request.map);
        } catch (const Error& e) {
            throw Error("--map: " + std::string(e.what()));
        }
    }
    const animation::Model source = load_model_file(request.source);
    if (source.clips.empty()) throw Error(where + ": the file has no clips to retarget");
    int clip = 0;
    try {
        clip = samples::find_clip(source, request.clip);
    } catch (const Error& e) {
        throw Error(where + ": " + e.what());
    }

    animation::MapReport report;
    if (request.map.empty()) {
        map = animation::humanoid_map(source.skeleton, target.skeleton, &report);
        if (map.pairs.empty())
            throw Error(where + ": the built-in humanoid map found no joints to pair with " + target.source +
                        " (give --map MAP.json)");
    }
    animation::Retargeter retargeter;
    try {
        retargeter = animation::Retargeter(source.skeleton, target.skeleton, map);
    } catch (const Error& e) {
        throw Error((request.map.empty() ? where + " (built-in humanoid map)" : "--map " + request.map) + ": " +
                    without_prefix(e.what()));
    }
    const animation::Clip& from = source.clips[std::size_t(clip)];
    animation::Clip retargeted = animation::retarget_clip(retargeter, from);

    char line[512];
    std::snprintf(line, sizeof line,
                  "retarget: %s clip '%s' (%.6g s) onto %s: %zu joints paired by %s, root '%s' -> '%s', "
                  "hip-height ratio %.6g\n",
                  request.source.c_str(), from.name().c_str(), double(from.duration()), target.source.c_str(),
                  retargeter.mapped_count(), request.map.empty() ? "the built-in humanoid map" : request.map.c_str(),
                  source.skeleton.name(std::size_t(retargeter.source_root())).c_str(),
                  target.skeleton.name(std::size_t(retargeter.target_root())).c_str(), double(retargeter.root_scale()));
    std::string text = line;
    if (request.map.empty()) {
        std::string lines = report.text();
        for (std::size_t start = 0; start < lines.size();) {
            const std::size_t end = lines.find('\n', start);
            text += "retarget: " + lines.substr(start, end - start) + "\n";
            if (end == std::string::npos) break;
            start = end + 1;
        }
    }
    target.clips.clear();
    target.clips.push_back(std::move(retargeted));
    return text;
}

}  // namespace sinew::viewer
