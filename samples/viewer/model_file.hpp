#pragma once
// How the sinew command reads every model file: import::load_isolated (a crash or hang inside
// Assimp is one error line, not the command's death) unless `--in-process` was given.
#include <sinew/import/load.hpp>

#include <string>

namespace sinew::viewer {

// main() sets this from `--in-process`, before any subcommand runs.
void load_models_in_process(bool in_process);

animation::Model load_model_file(const std::string& path, const import::Options& options = {});

}  // namespace sinew::viewer
