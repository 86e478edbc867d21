// sinew pose (MODEL | --demo) [--clip C] [--time T] [--root-motion [--root-joint NAME]]
//            [--ik JOINT=x,y,z [--pole x,y,z]] [--retarget SOURCE [--map MAP.json]]
//            (--obj OUT.obj | --joints OUT.json)...
// The pose at a time in world space: skinned positions as OBJ, every joint as JSON.
#include "commands.hpp"
#include "model_file.hpp"
#include "retarget_file.hpp"

#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/root_motion.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/two_bone_ik.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/import/load.hpp>

#include <glm/gtc/quaternion.hpp>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace sinew::viewer {

namespace {

int choose_clip(const animation::Model& model, const std::string& text) {
    if (model.clips.empty()) return -1;  // bind pose
    std::int32_t named = model.find_clip(text);
    if (named >= 0) return named;
    bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
    if (!digits)
        throw Error("--clip: no clip named '" + text + "' (the model has " + std::to_string(model.clips.size()) +
                    " clips; see sinew info)");
    return cli::parse_int("--clip", text, 0, int(model.clips.size()) - 1);
}

glm::vec3 parse_vector(const char* flag, const std::string& text) {
    const std::vector<double> v = cli::parse_numbers(flag, text, 3);
    const glm::vec3 r{float(v[0]), float(v[1]), float(v[2])};
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z))
        throw Error(std::string(flag) + ": '" + text + "' is not three finite numbers");
    return r;
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += char(c);
        } else if (c < 0x20) {
            char buffer[8];
            std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
            out += buffer;
        } else {
            out += char(c);
        }
    }
    return out + "\"";
}

// Written beside the target, renamed over it once every output is complete, so a reader never
// sees half a file and bad input leaves nothing behind.
struct Output {
    std::string flag, path, temp;
};

void write(Output& out, const std::function<void(std::FILE*)>& body) {
    // The rename below would replace a device or pipe of that name, and fail on a folder only
    // after the other output is written.
    std::error_code ec;
    const auto status = std::filesystem::status(out.path, ec);
    if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        throw Error(out.flag + ": " + out.path + " " +
                    (std::filesystem::is_directory(status) ? "is a folder" : "is not a regular file"));
    out.temp = out.path + ".tmp." + std::to_string(::getpid());
    std::FILE* f = std::fopen(out.temp.c_str(), "w");
    if (!f) throw Error(out.flag + ": cannot write " + out.temp + ": " + std::strerror(errno));
    body(f);
    bool ok = std::fflush(f) == 0 && !std::ferror(f);
    ok = std::fclose(f) == 0 && ok;
    if (!ok) {
        std::remove(out.temp.c_str());
        throw Error(out.flag + ": writing " + out.temp + " failed");
    }
}

// The joint whose translation moves first in the skeleton (the hips, usually): what
// --root-motion extracts when --root-joint does not say.
std::int32_t moving_root(const animation::Model& model, const animation::Clip& clip) {
    for (std::size_t j = 0; j < clip.joint_count(); ++j) {
        const auto track = clip.translation(j);
        for (std::size_t k = 1; k < track.values.size(); ++k)
            if (glm::length(track.values[k] - track.values[0]) > 0.0f) return std::int32_t(j);
    }
    (void)model;
    return -1;
}

}  // namespace

int pose_command(cli::Args& args) {
    const bool demo = args.flag("--demo");
    const auto clip_given = args.value("--clip");
    const std::string clip_text = clip_given.value_or("0");
    const double seconds = cli::parse_double("--time", args.value_or("--time", "0"));
    const auto obj = args.value("--obj");
    const auto joints_json = args.value("--joints");
    const std::string skinning = args.value_or("--skinning", "linear");
    const bool root_motion = args.flag("--root-motion");
    const auto root_joint = args.value("--root-joint");
    const auto ik = args.value("--ik");
    const auto pole_text = args.value("--pole");
    const auto retarget = args.value("--retarget");
    const auto map = args.value("--map");
    const auto influences = args.value("--influences");
    auto path = args.positional();
    args.finish();
    if (demo && path) throw Error("give a MODEL file or --demo, not both");
    if (!demo && !path) throw Error("needs a model file or --demo: sinew pose (MODEL | --demo) --obj OUT.obj");
    if (demo && influences) throw Error("--influences: only for a MODEL file");
    if (!obj && !joints_json) throw Error("--obj or --joints: needed (where to write the pose)");
    if (obj && joints_json &&
        std::filesystem::path(*obj).lexically_normal() == std::filesystem::path(*joints_json).lexically_normal())
        throw Error("--obj and --joints: both name " + *obj);
    if (root_joint && !root_motion) throw Error("--root-joint: only with --root-motion");
    if (pole_text && !ik) throw Error("--pole: only with --ik");
    if (map && !retarget) throw Error("--map: only with --retarget SOURCE");
    if (!std::isfinite(seconds)) throw Error("--time: not a finite number");
    const animation::SkinningMethod method = parse_skinning("--skinning", skinning);
    std::string ik_joint;
    glm::vec3 ik_target(0.0f);
    if (ik) {
        const auto equals = ik->rfind('=');
        if (equals == std::string::npos || equals == 0)
            throw Error("--ik: '" + *ik + "' is not JOINT=x,y,z");
        ik_joint = ik->substr(0, equals);
        ik_target = parse_vector("--ik", ik->substr(equals + 1));
    }
    const std::optional<glm::vec3> pole =
        pole_text ? std::optional<glm::vec3>(parse_vector("--pole", *pole_text)) : std::nullopt;

    import::Options options;
    if (influences) options.max_influences = cli::parse_int("--influences", *influences, 1, 8);
    animation::Model model = demo ? sinew::demo::make_character() : load_model_file(*path, options);
    const animation::Skeleton& skeleton = model.skeleton;
    // --retarget: --clip picks SOURCE's clip, which becomes the model's only one.
    const std::string retarget_note =
        retarget ? retarget_model(model, {*retarget, map.value_or(""), clip_given.value_or("")}) : std::string();
    const int clip = retarget ? 0 : choose_clip(model, clip_text);

    // Root motion: the clip's travel taken out of it and put back as the world transform.
    glm::mat4 world(1.0f);
    std::string motion_note;
    if (root_motion) {
        if (clip < 0) throw Error("--root-motion: the model has no clip");
        animation::Clip& c = model.clips[std::size_t(clip)];
        animation::MotionTrack track;
        if (demo && !retarget && c.name() == "walk" && !root_joint) {
            track = sinew::demo::make_walk_motion();
            motion_note = "the demo walk's motion";
        } else {
            std::int32_t j = root_joint ? skeleton.find(*root_joint) : moving_root(model, c);
            if (root_joint && j < 0) throw Error("--root-joint: no joint named '" + *root_joint + "'");
            if (j < 0)
                throw Error("--root-motion: clip '" + c.name() +
                            "' translates no joint; name the root joint with --root-joint");
            animation::MotionExtraction settings;
            settings.joint = j;
            track = animation::extract_root_motion(c, skeleton, settings);
            motion_note = "extracted from '" + skeleton.name(std::size_t(j)) + "'";
        }
        const animation::Motion m = track.at(seconds);
        world = animation::to_matrix(m);
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, ": moved (%.6g, %.6g, %.6g), turned %.6g deg", double(m.translation.x),
                      double(m.translation.y), double(m.translation.z), double(glm::degrees(m.yaw)));
        motion_note += buffer;
    }

    animation::Pose locals(skeleton);
    if (clip >= 0) {
        const animation::Clip& c = model.clips[std::size_t(clip)];
        animation::SamplingContext context(c);
        if (!animation::SamplingJob{&c, float(seconds), animation::Wrap::loop, &context, skeleton.rest(), locals}.run())
            throw Error("--clip: clip '" + c.name() + "' does not fit the skeleton");
    }
    std::vector<glm::mat4> models(skeleton.size());
    animation::LocalToModelJob{&skeleton, locals, models, world}.run();

    // Two-bone IK on JOINT, its parent and grandparent, toward a world-space target.
    std::string ik_note;
    if (ik) {
        const std::int32_t end = skeleton.find(ik_joint);
        if (end < 0) throw Error("--ik: no joint named '" + ik_joint + "'");
        const std::int32_t middle = skeleton.parent(std::size_t(end));
        const std::int32_t start = middle < 0 ? -1 : skeleton.parent(std::size_t(middle));
        if (start < 0) throw Error("--ik: joint '" + ik_joint + "' needs a parent and a grandparent");
        const glm::vec3 s(models[std::size_t(start)][3]), m(models[std::size_t(middle)][3]), e(models[std::size_t(end)][3]);
        const glm::vec3 line = glm::length(e - s) > 0.0f ? glm::normalize(e - s) : glm::vec3(0, -1, 0);
        // Without --pole, the chain keeps the side it bends to now (+Z when straight).
        glm::vec3 bend = (m - s) - line * glm::dot(m - s, line);
        if (glm::length(bend) < 1e-4f * glm::length(m - s)) bend = glm::vec3(0, 0, 1);
        const glm::vec3 pole_vector = pole ? *pole : bend;
        // The hinge: across the bent chain, or across the chain and the pole when straight.
        glm::vec3 hinge = glm::cross(e - m, s - m);
        if (glm::length(hinge) < 1e-4f * glm::length(e - m) * glm::length(s - m)) {
            hinge = glm::cross(pole_vector, line);
            if (glm::length(hinge) < 1e-6f) hinge = glm::cross(line, std::abs(line.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
        }
        glm::mat3 r(models[std::size_t(middle)]);
        for (int k = 0; k < 3; ++k) r[k] = glm::length(r[k]) > 0.0f ? glm::normalize(r[k]) : r[k];
        const glm::vec3 axis = glm::transpose(r) * glm::normalize(hinge);
        glm::quat start_correction, middle_correction;
        bool reached = false;
        animation::TwoBoneIKJob job{&skeleton, models, start, middle, end, ik_target, pole_vector, axis};
        job.start_correction = &start_correction;
        job.middle_correction = &middle_correction;
        job.reached = &reached;
        if (const char* problem = job.problem()) throw Error(std::string("--ik: ") + problem);
        job.run();
        animation::apply_correction(locals.joints[std::size_t(start)], start_correction);
        animation::apply_correction(locals.joints[std::size_t(middle)], middle_correction);
        animation::LocalToModelJob{&skeleton, locals, models, world, start}.run();
        const float miss = glm::length(glm::vec3(models[std::size_t(end)][3]) - ik_target);
        char buffer[200];
        std::snprintf(buffer, sizeof buffer, "ik: '%s' (from '%s' and '%s') %s, %.6g from the target", ik_joint.c_str(),
                      skeleton.name(std::size_t(start)).c_str(), skeleton.name(std::size_t(middle)).c_str(),
                      reached ? "reached" : "out of reach", double(miss));
        ik_note = buffer;
    }
    for (const glm::mat4& m : models)
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(m[c].x) || !std::isfinite(m[c].y) || !std::isfinite(m[c].z))
                throw Error("pose: a joint matrix is not finite");

    const std::string source = demo ? std::string("--demo") : *path;
    const std::string clip_name = clip < 0 ? "none (bind pose)" : "'" + model.clips[std::size_t(clip)].name() + "'";
    std::vector<Output> outputs;
    std::size_t vertices = 0;
    try {
        if (obj) {
            const auto posed = animation::pose_model(model, models, method);
            outputs.push_back({"--obj", *obj, {}});
            write(outputs.back(), [&](std::FILE* f) {
                std::fprintf(f, "# sinew pose %s clip %s time %.9g s (%s skinning)%s, world space\n", source.c_str(),
                             clip_name.c_str(), seconds, skinning.c_str(), root_motion ? " with root motion" : "");
                std::size_t base = 1;
                for (std::size_t m = 0; m < model.meshes.size(); ++m) {
                    std::fprintf(f, "o %zu_%s\n", m, model.meshes[m].name.c_str());
                    for (const glm::vec3& p : posed[m].positions)
                        std::fprintf(f, "v %.9g %.9g %.9g\n", double(p.x), double(p.y), double(p.z));
                    const auto& indices = model.meshes[m].indices;
                    for (std::size_t i = 0; i + 2 < indices.size(); i += 3)
                        std::fprintf(f, "f %zu %zu %zu\n", base + indices[i], base + indices[i + 1], base + indices[i + 2]);
                    base += posed[m].positions.size();
                }
                vertices = base - 1;
            });
        }
        if (joints_json) {
            outputs.push_back({"--joints", *joints_json, {}});
            write(outputs.back(), [&](std::FILE* f) {
                std::fprintf(f, "{\"joints\": [\n");
                for (std::size_t j = 0; j < skeleton.size(); ++j) {
                    const glm::mat4& m = models[j];
                    std::fprintf(f, "  {\"name\": %s, \"parent\": %d, \"position\": [%.9g, %.9g, %.9g], \"matrix\": [",
                                 json_string(skeleton.name(j)).c_str(), int(skeleton.parent(j)), double(m[3].x),
                                 double(m[3].y), double(m[3].z));
                    for (int k = 0; k < 16; ++k) std::fprintf(f, "%s%.9g", k ? ", " : "", double(m[k / 4][k % 4]));
                    std::fprintf(f, "]}%s\n", j + 1 < skeleton.size() ? "," : "");
                }
                std::fprintf(f, "]}\n");
            });
        }
    } catch (...) {
        for (const Output& o : outputs) std::remove(o.temp.c_str());
        throw;
    }
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        if (std::rename(outputs[i].temp.c_str(), outputs[i].path.c_str()) != 0) {
            const int e = errno;
            for (std::size_t k = i; k < outputs.size(); ++k) std::remove(outputs[k].temp.c_str());
            throw Error(outputs[i].flag + ": cannot rename " + outputs[i].temp + " to " + outputs[i].path + ": " +
                        std::strerror(e));
        }
    }
    if (retarget) std::fputs(retarget_note.c_str(), stdout);
    if (root_motion) std::printf("root motion %s\n", motion_note.c_str());
    if (ik) std::printf("%s\n", ik_note.c_str());
    if (obj) std::printf("wrote %s: %zu meshes, %zu vertices\n", obj->c_str(), model.meshes.size(), vertices);
    if (joints_json) std::printf("wrote %s: %zu joints\n", joints_json->c_str(), skeleton.size());
    return 0;
}

}  // namespace sinew::viewer
