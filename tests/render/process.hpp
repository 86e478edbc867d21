#pragma once
// Runs a program of the build and captures its exit code and its output (stdout and stderr).
#include <string>
#include <vector>

namespace sinew::test {

struct RunResult {
    int exit_code = -1;
    std::string output;
};

// `environment` entries are "NAME=value" added for the child only.
RunResult run_program(const std::string& program, const std::vector<std::string>& args,
                      const std::vector<std::string>& environment = {});

std::string bin(const std::string& name);  // the path of a program in the build's bin/

}  // namespace sinew::test
