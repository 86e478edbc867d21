#pragma once
// "render: 12/60" on a terminal, rewritten in place; nothing when stderr is not a terminal.
#include <unistd.h>

#include <cstdio>

namespace sinew::viewer {

class Progress {
public:
    Progress(const char* what, int total) : what_(what), total_(total), enabled_(isatty(2) == 1 && total > 1) {}
    void step(int done) const {
        if (enabled_) std::fprintf(stderr, "\r%s: %d/%d", what_, done, total_);
    }
    ~Progress() {
        if (enabled_) std::fputc('\n', stderr);
    }

private:
    const char* what_;
    int total_;
    bool enabled_;
};

}  // namespace sinew::viewer
