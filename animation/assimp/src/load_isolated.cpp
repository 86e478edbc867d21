#include <sinew/animation/error.hpp>
#include <sinew/animation/model_binary.hpp>
#include <sinew/import/load.hpp>

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>

namespace sinew::import {

namespace {

// What the child sends: one byte saying which, then the model's bytes or an error's text.
enum class Reply : std::uint8_t { model = 1, error = 2, out_of_memory = 3 };

bool write_all(int fd, const std::uint8_t* data, std::size_t size) {
    while (size) {
        ssize_t n = ::write(fd, data, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        data += n;
        size -= std::size_t(n);
    }
    return true;
}

std::size_t mapped_bytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long pages = 0;
    if (std::fscanf(f, "%lu", &pages) != 1) pages = 0;
    std::fclose(f);
    return std::size_t(pages) * std::size_t(sysconf(_SC_PAGESIZE));
}

[[noreturn]] void run_child(int fd, const std::string& path, const Options& options, const Isolation& isolation) {
    // A crash is the child's own death by signal, seen by the parent, not whatever handler the
    // host program (or a sanitizer, or a fuzzer) installed.
    for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGTRAP, SIGSYS}) std::signal(sig, SIG_DFL);
    std::signal(SIGPIPE, SIG_IGN);
    // Some of Assimp's parsers write straight to std::cerr or std::cout (OpenDDL's "nullptr
    // returned by creating DDLNode."); the caller gets the import's error as one line instead.
    // File descriptor 2 stays open, so a sanitizer's report of a crash is still seen.
    std::cerr.rdbuf(nullptr);
    std::cout.rdbuf(nullptr);
    rlimit none{0, 0};
    setrlimit(RLIMIT_CORE, &none);
    // A limit past what the address space can hold (2^44 MiB wrapped to 0 bytes) is none.
    if (isolation.memory_mib && isolation.memory_mib < (std::size_t(1) << 40)) {
        const rlim_t limit = rlim_t(mapped_bytes()) + rlim_t(isolation.memory_mib) * 1024 * 1024;
        rlimit memory{limit, limit};
        setrlimit(RLIMIT_AS, &memory);
    }
    std::vector<std::uint8_t> reply;
    try {
        try {
            const std::vector<std::uint8_t> bytes = animation::to_bytes(load(path, options));
            reply.reserve(bytes.size() + 1);
            reply.push_back(std::uint8_t(Reply::model));
            reply.insert(reply.end(), bytes.begin(), bytes.end());
        } catch (const Error& e) {
            const std::string what = e.what();
            // Assimp turns std::bad_alloc into its error string.
            const bool memory = what.find("std::bad_alloc") != std::string::npos;
            reply.assign(1, std::uint8_t(memory ? Reply::out_of_memory : Reply::error));
            reply.insert(reply.end(), what.begin(), what.end());
        }
    } catch (const std::bad_alloc&) {
        reply.assign(1, std::uint8_t(Reply::out_of_memory));
    } catch (...) {
        _exit(3);  // the parent says the importer failed without a reply
    }
    _exit(write_all(fd, reply.data(), reply.size()) ? 0 : 4);
}

std::string seconds_text(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", seconds);
    return text;
}

}  // namespace

animation::Model load_isolated(const std::string& path, const Options& options, const Isolation& isolation) {
    auto fail = [&](const std::string& what) -> Error { return Error("import: " + path + ": " + what); };
    if (!(isolation.seconds > 0.0) || !std::isfinite(isolation.seconds))
        throw fail("isolation.seconds is " + seconds_text(isolation.seconds) + ", it must be a time > 0");
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw fail(std::string("cannot make a pipe for the importer: ") + std::strerror(errno));
    std::fflush(nullptr);  // nothing buffered is written twice
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int e = errno;
        ::close(fds[0]);
        ::close(fds[1]);
        throw fail(std::string("cannot start the importer process: ") + std::strerror(e));
    }
    if (pid == 0) {
        ::close(fds[0]);
        run_child(fds[1], path, options, isolation);
    }
    ::close(fds[1]);

    using clock = std::chrono::steady_clock;
    // Held under a century: past about 292 years the nanosecond count leaves 64 bits.
    const double seconds = std::min(isolation.seconds, 3.0e9);
    const auto deadline = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(seconds));
    std::vector<std::uint8_t> reply;
    bool timed_out = false, read_error = false;
    std::uint8_t chunk[65536];
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now()).count();
        if (left <= 0) {
            timed_out = true;
            break;
        }
        pollfd p{fds[0], POLLIN, 0};
        const int ready = ::poll(&p, 1, int(std::min<long long>(left, 1 << 30)));
        if (ready < 0 && errno == EINTR) continue;
        if (ready < 0) {
            read_error = true;
            break;
        }
        if (ready == 0) continue;  // the deadline is checked above
        const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            read_error = true;
            break;
        }
        if (n == 0) break;
        reply.insert(reply.end(), chunk, chunk + n);
    }
    ::close(fds[0]);
    if (timed_out || read_error) ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (timed_out) throw fail("the importer ran past " + seconds_text(isolation.seconds) + " s");
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        // The kernel kills a process past RLIMIT_AS's stack growth with SIGSEGV; a plain
        // SIGKILL that is not ours is the OOM killer.
        if (sig == SIGKILL) throw fail("the importer was killed (signal 9; out of memory?)");
        throw fail("the importer crashed (signal " + std::to_string(sig) + ")");
    }
    if (read_error) throw fail("cannot read the importer's reply");
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    // Without a reply, an exit status is a crash the child reported itself (a sanitizer's
    // report ends in exit status 1) or an exception that is not sinew::Error (3).
    if (reply.empty() || code != 0)
        throw fail("the importer crashed (exit status " + std::to_string(code) + " without a reply)");
    const auto kind = Reply(reply[0]);
    const std::span<const std::uint8_t> body(reply.data() + 1, reply.size() - 1);
    if (kind == Reply::out_of_memory)
        throw fail("the importer ran out of memory (limit " + std::to_string(isolation.memory_mib) + " MiB)");
    if (kind == Reply::error) throw Error(std::string(body.begin(), body.end()));
    if (kind != Reply::model) throw fail("the importer's reply is not one it sends");
    return animation::model_from_bytes(body, "import: " + path);
}

}  // namespace sinew::import
