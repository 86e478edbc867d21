// sinew pose MODEL --clip C --time T --obj OUT.obj: skinned world-space positions as OBJ.
#include "commands.hpp"
#include "model_file.hpp"

#include <sinew/animation/model_pose.hpp>
#include <sinew/import/load.hpp>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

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

}  // namespace

int pose_command(cli::Args& args) {
    const std::string clip_text = args.value_or("--clip", "0");
    const double seconds = cli::parse_double("--time", args.value_or("--time", "0"));
    const auto obj = args.value("--obj");
    const std::string skinning = args.value_or("--skinning", "linear");
    auto path = args.positional();
    args.finish();
    if (!path) throw Error("needs a model file: sinew pose MODEL --obj OUT.obj");
    if (!obj) throw Error("--obj: needed (where to write the OBJ)");
    animation::SkinningMethod method;
    if (skinning == "linear")
        method = animation::SkinningMethod::linear;
    else if (skinning == "dq")
        method = animation::SkinningMethod::dual_quaternion;
    else
        throw Error("--skinning: '" + skinning + "' is not linear or dq");

    const animation::Model model = load_model_file(*path);
    const int clip = choose_clip(model, clip_text);
    const auto posed = animation::pose_model(model, clip, float(seconds), method);

    // Written beside the target and renamed over it, so a reader never sees half a file.
    const std::string temp = *obj + ".tmp." + std::to_string(::getpid());
    std::FILE* f = std::fopen(temp.c_str(), "w");
    if (!f) throw Error("--obj: cannot write " + temp + ": " + std::strerror(errno));
    std::fprintf(f, "# sinew pose %s clip %s time %.9g s (%s skinning), world space\n", path->c_str(),
                 clip < 0 ? "none (bind pose)" : ("'" + model.clips[std::size_t(clip)].name() + "'").c_str(),
                 seconds, skinning.c_str());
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
    bool ok = std::fflush(f) == 0 && !std::ferror(f);
    ok = std::fclose(f) == 0 && ok;
    if (!ok) {
        std::remove(temp.c_str());
        throw Error("--obj: writing " + temp + " failed");
    }
    if (std::rename(temp.c_str(), obj->c_str()) != 0) {
        int e = errno;
        std::remove(temp.c_str());
        throw Error("--obj: cannot rename " + temp + " to " + *obj + ": " + std::strerror(e));
    }
    std::printf("wrote %s: %zu meshes, %zu vertices\n", obj->c_str(), model.meshes.size(), base - 1);
    return 0;
}

}  // namespace sinew::viewer
