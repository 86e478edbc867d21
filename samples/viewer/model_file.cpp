#include "model_file.hpp"

#include <sinew/animation/error.hpp>

namespace sinew::viewer {

namespace {
bool in_process_loads = false;
}

void load_models_in_process(bool in_process) { in_process_loads = in_process; }

animation::Model load_model_file(const std::string& path, const import::Options& options) {
    return in_process_loads ? import::load(path, options) : import::load_isolated(path, options);
}

animation::SkinningMethod parse_skinning(const std::string& flag, const std::string& text) {
    if (text == "linear") return animation::SkinningMethod::linear;
    if (text == "dq") return animation::SkinningMethod::dual_quaternion;
    throw Error(flag + ": '" + text + "' is not linear or dq");
}

}  // namespace sinew::viewer
