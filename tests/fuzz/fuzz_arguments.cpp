// libFuzzer target for the command-line parser the samples and the sinew command share: the
// input, split at NUL bytes, is an argument list taken the way the commands take theirs.
#include "cli.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> storage;
    std::string current;
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == 0) {
            storage.push_back(current);
            current.clear();
        } else {
            current.push_back(char(data[i]));
        }
    }
    storage.push_back(current);
    std::vector<std::string_view> views(storage.begin(), storage.end());
    try {
        sinew::cli::Args args(views);
        (void)args.flag("--headless");
        if (auto v = args.value("--frames")) (void)sinew::cli::parse_int("--frames", *v, 1, 100000);
        if (auto v = args.value("--size")) (void)sinew::cli::parse_size("--size", *v);
        if (auto v = args.value("--time")) (void)sinew::cli::parse_double("--time", *v);
        if (auto v = args.value("--camera")) (void)sinew::cli::parse_numbers("--camera", *v, 3);
        (void)args.value_or("--out", "out");
        while (args.positional()) {
        }
        args.finish();
    } catch (const sinew::Error&) {
    }
    return 0;
}
