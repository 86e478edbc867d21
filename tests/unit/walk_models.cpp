// walk_models DIR [--seconds S] [--jobs N] [--verbose]: loads every file under DIR with
// sinew::import::load, each in its own child process with a time limit, and fails when any
// child crashes (a signal), hangs (alarm), or leaves load() with anything but sinew::Error.
// A file that is refused with a clear sinew::Error is fine: that is the point of invalid/.
#include <sinew/animation/error.hpp>
#include <sinew/import/load.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace {

enum Outcome { loaded = 0, refused = 1, other_exception = 3 };

[[noreturn]] void child(const std::string& path, unsigned seconds) {
    alarm(seconds);  // SIGALRM's default action kills the child: a hang shows as a signal
    int code = loaded;
    try {
        sinew::animation::Model model = sinew::import::load(path);
        (void)model;
    } catch (const sinew::Error&) {
        code = refused;
    } catch (...) {
        code = other_exception;
    }
    std::fflush(nullptr);
    _exit(code);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: walk_models DIR [--seconds S] [--jobs N] [--verbose]\n");
        return 2;
    }
    std::string root = argv[1];
    unsigned seconds = 60, jobs = 2;
    bool verbose = false;
    for (int i = 2; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--seconds" && i + 1 < argc) seconds = unsigned(std::atoi(argv[++i]));
        else if (a == "--jobs" && i + 1 < argc) jobs = std::max(1, std::atoi(argv[++i]));
        else if (a == "--verbose") verbose = true;
        else {
            std::fprintf(stderr, "walk_models: unknown argument '%s'\n", a.c_str());
            return 2;
        }
    }
    std::vector<std::string> files;
    std::error_code ec;
    for (auto it = std::filesystem::recursive_directory_iterator(root, ec); !ec && it != std::filesystem::end(it);
         it.increment(ec))
        if (it->is_regular_file(ec)) files.push_back(it->path().string());
    if (ec || files.empty()) {
        std::fprintf(stderr, "walk_models: no files under %s\n", root.c_str());
        return 2;
    }
    std::sort(files.begin(), files.end());

    std::map<pid_t, std::size_t> running;
    std::size_t next = 0, counts[4] = {0, 0, 0, 0};
    std::vector<std::string> failures;
    while (next < files.size() || !running.empty()) {
        while (next < files.size() && running.size() < jobs) {
            std::fflush(nullptr);
            pid_t pid = fork();
            if (pid < 0) {
                std::perror("walk_models: fork");
                return 2;
            }
            if (pid == 0) child(files[next], seconds);
            running[pid] = next++;
        }
        int status = 0;
        pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) break;
        auto it = running.find(pid);
        if (it == running.end()) continue;
        const std::string& file = files[it->second];
        running.erase(it);
        if (WIFSIGNALED(status)) {
            int sig = WTERMSIG(status);
            failures.push_back(file + ": " + (sig == SIGALRM ? "took longer than " + std::to_string(seconds) + " s"
                                                             : std::string("killed by ") + strsignal(sig)));
        } else if (WIFEXITED(status) && WEXITSTATUS(status) <= 1) {
            ++counts[WEXITSTATUS(status)];
            if (verbose) std::printf("%s %s\n", WEXITSTATUS(status) == 0 ? "loaded " : "refused", file.c_str());
        } else {
            failures.push_back(file + ": exit status " + std::to_string(WEXITSTATUS(status)) +
                               (WEXITSTATUS(status) == other_exception ? " (an exception that is not sinew::Error)" : ""));
        }
    }
    for (const std::string& f : failures) std::printf("FAIL %s\n", f.c_str());
    std::printf("%zu files: %zu loaded, %zu refused with a sinew::Error, %zu failed\n", files.size(), counts[loaded],
                counts[refused], failures.size());
    return failures.empty() ? 0 : 1;
}
