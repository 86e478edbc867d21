// walk_models DIR --manifest FILE [--update] [--seconds S] [--jobs N] [--verbose]: loads every
// file under DIR with sinew::import::load, each in its own child process with a time limit, and
// compares each file's outcome with the checked-in manifest (one "OUTCOME PATH" line per file,
// PATH relative to DIR; OUTCOME is load, refused, crash, hang or exception). Any difference
// fails: a file that stops loading, starts loading, crashes, or is new or gone. A file that is
// refused with a clear sinew::Error is fine when the manifest says so: that is the point of
// invalid/. --update rewrites the manifest instead (changes to it are reviewed like code).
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
#include <fstream>
#include <map>
#include <sstream>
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
        std::fprintf(stderr, "usage: walk_models DIR --manifest FILE [--update] [--seconds S] [--jobs N] [--verbose]\n");
        return 2;
    }
    std::string root = argv[1];
    unsigned seconds = 60, jobs = 2;
    bool verbose = false, update = false;
    std::string manifest;
    for (int i = 2; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--seconds" && i + 1 < argc) seconds = unsigned(std::atoi(argv[++i]));
        else if (a == "--jobs" && i + 1 < argc) jobs = std::max(1, std::atoi(argv[++i]));
        else if (a == "--verbose") verbose = true;
        else if (a == "--manifest" && i + 1 < argc) manifest = argv[++i];
        else if (a == "--update") update = true;
        else {
            std::fprintf(stderr, "walk_models: unknown argument '%s'\n", a.c_str());
            return 2;
        }
    }
    if (manifest.empty()) {
        std::fprintf(stderr, "walk_models: --manifest FILE is needed\n");
        return 2;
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
    std::size_t next = 0;
    std::map<std::string, std::string> outcome;  // relative path -> outcome
    std::map<std::string, std::string> detail;
    auto relative = [&](const std::string& file) { return std::filesystem::path(file).lexically_relative(root).string(); };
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
        const std::string file = relative(files[it->second]);
        running.erase(it);
        if (WIFSIGNALED(status)) {
            const int sig = WTERMSIG(status);
            outcome[file] = sig == SIGALRM ? "hang" : "crash";
            detail[file] = sig == SIGALRM ? "took longer than " + std::to_string(seconds) + " s"
                                          : std::string("killed by ") + strsignal(sig);
        } else if (WIFEXITED(status) && WEXITSTATUS(status) <= 1) {
            outcome[file] = WEXITSTATUS(status) == loaded ? "load" : "refused";
        } else {
            outcome[file] = "exception";
            detail[file] = "exit status " + std::to_string(WEXITSTATUS(status)) +
                           (WEXITSTATUS(status) == other_exception ? " (an exception that is not sinew::Error)" : "");
        }
        if (verbose) std::printf("%s %s\n", outcome[file].c_str(), file.c_str());
    }
    std::map<std::string, std::size_t> counts;
    for (const auto& [file, what] : outcome) ++counts[what];
    std::printf("%zu files:", outcome.size());
    for (const char* what : {"load", "refused", "crash", "hang", "exception"}) std::printf(" %zu %s,", counts[what], what);
    std::printf("\n");

    if (update) {
        std::ofstream out(manifest);
        out << "# walk_models: what sinew::import::load makes of every file of assimp-testmodels (Debian 12).\n"
               "# Regenerate with walk_models DIR --manifest FILE --update; review every changed line.\n";
        for (const auto& [file, what] : outcome) out << what << ' ' << file << '\n';
        if (!out) {
            std::fprintf(stderr, "walk_models: cannot write %s\n", manifest.c_str());
            return 2;
        }
        std::printf("wrote %s\n", manifest.c_str());
        return 0;
    }
    std::ifstream in(manifest);
    if (!in) {
        std::fprintf(stderr, "walk_models: cannot read %s\n", manifest.c_str());
        return 2;
    }
    std::map<std::string, std::string> expected;
    std::map<std::string, std::size_t> expected_counts;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        const auto space = line.find(' ');
        if (space == std::string::npos) {
            std::fprintf(stderr, "walk_models: %s: bad line '%s'\n", manifest.c_str(), line.c_str());
            return 2;
        }
        expected[line.substr(space + 1)] = line.substr(0, space);
        ++expected_counts[line.substr(0, space)];
    }
    std::size_t differences = 0;
    for (const auto& [file, what] : outcome) {
        auto e = expected.find(file);
        const std::string want = e == expected.end() ? "(not in the manifest)" : e->second;
        if (want != what) {
            ++differences;
            std::printf("DIFF %s: %s, the manifest says %s%s\n", file.c_str(), what.c_str(), want.c_str(),
                        detail.count(file) ? (" (" + detail[file] + ")").c_str() : "");
        }
    }
    for (const auto& [file, what] : expected)
        if (!outcome.count(file)) {
            ++differences;
            std::printf("DIFF %s: missing, the manifest says %s\n", file.c_str(), what.c_str());
        }
    std::printf("the manifest: %zu files:", expected.size());
    for (const char* what : {"load", "refused", "crash", "hang", "exception"}) std::printf(" %zu %s,", expected_counts[what], what);
    std::printf(" %zu differences\n", differences);
    return differences ? 1 : 0;
}
