#pragma once
// A small command-line parser shared by the samples and the `sinew` command.
// Every problem throws sinew::Error with one line that names the flag and the value.
#include <sinew/animation/error.hpp>

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sinew::cli {

struct Size {
    int width = 0;
    int height = 0;
};

int parse_int(std::string_view flag, std::string_view text, int min_value, int max_value);
double parse_double(std::string_view flag, std::string_view text);
Size parse_size(std::string_view flag, std::string_view text);  // "WxH", each 1..16384
std::vector<double> parse_numbers(std::string_view flag, std::string_view text, std::size_t count);  // "x,y,z"

// Flags are "--name value" or "--name=value"; anything not starting with "--" is positional.
// Each flag may be taken once; finish() rejects whatever was left untaken.
class Args {
public:
    explicit Args(std::span<const std::string_view> args);
    Args(int argc, char** argv, int first = 1);

    bool flag(std::string_view name);                           // a switch without value
    std::optional<std::string> value(std::string_view name);   // a flag with a value
    std::string value_or(std::string_view name, std::string fallback);
    std::optional<std::string> positional();                   // the next positional argument
    void finish() const;                                        // throws on anything unused

private:
    struct Item {
        std::string text;
        bool used = false;
    };
    std::vector<Item> items_;
    std::size_t next_positional_ = 0;
};

}  // namespace sinew::cli
