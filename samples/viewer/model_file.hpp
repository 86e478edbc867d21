#pragma once
// How the sinew command reads every model file: import::load_isolated (a crash or hang inside
// Assimp is one error line, not the command's death) unless `--in-process` was given. And how
// it reads a skinning method (`--skinning linear|dq`, for pose, render and view).
#include <sinew/animation/skinning.hpp>
#include <sinew/import/load.hpp>

#include <string>

namespace sinew::viewer {

// main() sets this from `--in-process`, before any subcommand runs.
void load_models_in_process(bool in_process);

animation::Model load_model_file(const std::string& path, const import::Options& options = {});

// "linear" or "dq"; anything else throws sinew::Error naming `flag`.
animation::SkinningMethod parse_skinning(const std::string& flag, const std::string& text);

}  // namespace sinew::viewer
