#pragma once
// Runs a program of the build and captures its exit code and its output (stdout and stderr),
// and checks what a refused run said.
#include <gtest/gtest.h>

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

// Whether the ECMAScript regular expression `pattern` matches somewhere in `text`; `groups`, when
// given, gets the whole match and each group's text. <regex> takes seconds to compile, so only
// process.cpp includes it, once for every test program.
bool search(const std::string& text, const std::string& pattern, std::vector<std::string>* groups = nullptr);

// A refused run: exit status 2 and one line of output, which `pattern` matches somewhere.
::testing::AssertionResult refused(const RunResult& r, const std::string& pattern);

}  // namespace sinew::test
