#pragma once
// The benchmarks' main: Google Benchmark's, except that a benchmark that stops with
// SkipWithError (a GL error, a failed check) makes the program exit 1, so the CTest smoke runs
// catch it instead of printing the error and passing.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

namespace sinew::bench {

class ErrorCountingReporter : public benchmark::ConsoleReporter {
public:
    std::vector<std::string> errors;

    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs)
            if (r.error_occurred) errors.push_back(r.benchmark_name() + ": " + r.error_message);
    }

    // 1 and one line per failed benchmark when any failed, else 0.
    int exit_code() const {
        for (const std::string& e : errors) std::fprintf(stderr, "benchmark failed: %s\n", e.c_str());
        return errors.empty() ? 0 : 1;
    }
};

inline int run_benchmarks(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    ErrorCountingReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();
    return reporter.exit_code();
}

}  // namespace sinew::bench

#define SINEW_BENCHMARK_MAIN() \
    int main(int argc, char** argv) { return sinew::bench::run_benchmarks(argc, argv); }
