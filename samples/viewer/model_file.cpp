#include "model_file.hpp"

namespace sinew::viewer {

namespace {
bool in_process_loads = false;
}

void load_models_in_process(bool in_process) { in_process_loads = in_process; }

animation::Model load_model_file(const std::string& path, const import::Options& options) {
    return in_process_loads ? import::load(path, options) : import::load_isolated(path, options);
}

}  // namespace sinew::viewer
