#include "commands.hpp"
#include "model_file.hpp"

#include <cstdio>
#include <exception>
#include <string_view>
#include <vector>

namespace {

struct Command {
    std::string_view name;
    int (*run)(sinew::cli::Args&);
    std::string_view usage;
};

constexpr Command commands[] = {
    {"bake", sinew::viewer::bake_command,
     "bake (--demo | MODEL [--all-meshes] [--skip-degenerate] [--sun X,Y,Z] [--point X,Y,Z,I]) [--density T] [--ao N]\n"
     "        [--threads N] --out DIR  (DIR/lightmap.exr and lightmap.png)"},
    {"cascades", sinew::viewer::cascades_command,
     "cascades [--near N --far F --count M --lambda L --fov DEG --aspect A --light-dir X,Y,Z --resolution R "
     "--splits S0,..,SM --unstable]\n"
     "        [--bounds X0,Y0,Z0,X1,Y1,Z1] [--depth-fit] [--size WxH] [--demo [--time T]] [--json] [--diagram OUT.png]\n"
     "        [--report DIR]  (camera at the origin looking down -Z, or the demo scene's)"},
    {"compare", sinew::viewer::compare_command,
     "compare A.png B.png [--fail T] [--fail-percent P] [--hard-fail H] [--diff OUT.png]"},
    {"contact-sheet", sinew::viewer::contact_sheet_command, "contact-sheet OUT.png IMAGE... [--columns N] [--cell WIDTH]"},
    {"info", sinew::viewer::info_command, "info (MODEL [--max-palette N] [--influences 1..8] | --demo)"},
    {"render", sinew::viewer::render_command,
     "render (MODEL | --demo) [--clip C] [--time T | --frames N --fps F] [--size WxH] [--api gl33|gles30]\n"
     "        [--camera auto|x,y,z] [--skeleton] [--skinning linear|dq]\n"
     "        [--cascades M --lambda L --shadow-size R --pcf R --unstable --casters]\n"
     "        [--show lit|cascades|shadowmaps|texel-density] [--shadow-cache N] [--pcss SIZE] [--motion]\n"
     "        [--retarget SOURCE [--map MAP.json]] [--follow] --out DIR  (--follow: the camera travels with the\n"
     "        model's root; --camera is then relative to it)"},
    {"view", sinew::viewer::view_command,
     "view (MODEL | --demo) [--clip C] [--api gl33|gles30] [--size WxH] [--skeleton] [--skinning linear|dq] [--motion]\n"
     "        [--retarget SOURCE [--map MAP.json]] [--frames N [--screenshot OUT.png]]"},
    {"validate", sinew::viewer::validate_command, "validate SPEC.json --golden DIR [--update] [--report DIR]"},
    {"pose", sinew::viewer::pose_command,
     "pose (MODEL | --demo) (--obj OUT.obj | --joints OUT.json)... [--clip INDEX|NAME] [--time SECONDS]\n"
     "        [--skinning linear|dq] [--influences 1..8] [--root-motion [--root-joint NAME]]\n"
     "        [--ik JOINT=x,y,z [--pole x,y,z]] [--retarget SOURCE [--map MAP.json]]"},
};

void print_usage(std::FILE* to) {
    std::fputs("usage: sinew COMMAND ...\n", to);
    for (auto& c : commands) std::fprintf(to, "  sinew %.*s\n", int(c.usage.size()), c.usage.data());
    std::fputs("--retarget SOURCE (render, view, pose): the model plays SOURCE's clip (--clip picks it), retargeted\n"
               "onto its skeleton; MAP.json is {\"joints\": {\"SourceJoint\": \"TargetJoint\", ...}}, else the built-in\n"
               "humanoid map pairs joints by name\n"
               "every command: --help prints its usage; --in-process reads model files in this process\n"
               "(faster, but a crash or hang inside Assimp is then the command's own)\n",
               to);
}

}  // namespace

int main(int argc, char** argv) {
    // Model files are read in a child process unless told otherwise; the switch is the same
    // for every command, so it is taken out here.
    std::vector<char*> kept;
    for (int i = 0; i < argc; ++i) {
        if (i >= 2 && std::string_view(argv[i]) == "--in-process") sinew::viewer::load_models_in_process(true);
        else kept.push_back(argv[i]);
    }
    argc = int(kept.size());
    argv = kept.data();
    if (argc < 2) {
        std::fputs("sinew: needs a command (sinew --help lists them)\n", stderr);
        return 2;
    }
    if (std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h") {
        print_usage(stdout);
        return 0;
    }
    std::string_view name = argv[1];
    for (auto& c : commands) {
        if (c.name != name) continue;
        for (int i = 2; i < argc; ++i) {
            if (std::string_view(argv[i]) == "--help" || std::string_view(argv[i]) == "-h") {
                std::printf("usage: sinew %.*s\n", int(c.usage.size()), c.usage.data());
                return 0;
            }
        }
        try {
            sinew::cli::Args args(argc, argv, 2);
            return c.run(args);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "sinew %s: %s\n", argv[1], e.what());
            return 2;
        }
    }
    std::fprintf(stderr, "sinew: unknown command '%s' (sinew --help lists them)\n", argv[1]);
    return 2;
}
