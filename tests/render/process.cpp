#include "process.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <regex>

extern char** environ;

namespace sinew::test {

std::string bin(const std::string& name) { return std::string(SINEW_BIN_DIR) + "/" + name; }

RunResult run_program(const std::string& program, const std::vector<std::string>& args,
                      const std::vector<std::string>& environment) {
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) return {};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 2);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);

    std::vector<std::string> argv_strings{program};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_strings) argv.push_back(a.data());
    argv.push_back(nullptr);

    std::vector<std::string> env_strings;
    for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
    env_strings.insert(env_strings.end(), environment.begin(), environment.end());
    std::vector<char*> envp;
    for (auto& e : env_strings) envp.push_back(e.data());
    envp.push_back(nullptr);

    pid_t pid = 0;
    RunResult result;
    const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    close(pipe_fds[1]);
    if (spawned != 0) {
        close(pipe_fds[0]);
        result.output = "cannot start " + program + ": " + std::strerror(spawned);
        return result;
    }
    std::array<char, 4096> buffer;
    for (ssize_t n; (n = read(pipe_fds[0], buffer.data(), buffer.size())) > 0;) result.output.append(buffer.data(), std::size_t(n));
    close(pipe_fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return result;
}

bool search(const std::string& text, const std::string& pattern, std::vector<std::string>* groups) {
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(pattern))) return false;
    if (groups) groups->assign(m.begin(), m.end());
    return true;
}

::testing::AssertionResult refused(const RunResult& r, const std::string& pattern) {
    const auto lines = std::count(r.output.begin(), r.output.end(), '\n');
    if (r.exit_code != 2 || lines != 1 || !search(r.output, pattern))
        return ::testing::AssertionFailure() << "expected exit 2 and one line matching /" << pattern << "/, got exit "
                                             << r.exit_code << " and " << lines << " lines: " << r.output;
    return ::testing::AssertionSuccess();
}

}  // namespace sinew::test
