#include "cli.hpp"

#include <charconv>
#include <cmath>

namespace sinew::cli {

namespace {

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

}  // namespace

int parse_int(std::string_view flag, std::string_view text, int min_value, int max_value) {
    int value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size())
        throw Error(std::string(flag) + ": " + quoted(text) + " is not a whole number");
    if (value < min_value || value > max_value)
        throw Error(std::string(flag) + ": " + quoted(text) + " is outside " + std::to_string(min_value) + ".." +
                    std::to_string(max_value));
    return value;
}

double parse_double(std::string_view flag, std::string_view text) {
    double value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        throw Error(std::string(flag) + ": " + quoted(text) + " is not a finite number");
    return value;
}

Size parse_size(std::string_view flag, std::string_view text) {
    auto x = text.find('x');
    if (x == std::string_view::npos)
        throw Error(std::string(flag) + ": " + quoted(text) + " is not WIDTHxHEIGHT");
    auto w = text.substr(0, x), h = text.substr(x + 1);
    auto dimension = [&](std::string_view part) {
        int value = 0;
        auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
        if (ec != std::errc() || end != part.data() + part.size() || part.empty())
            throw Error(std::string(flag) + ": " + quoted(text) + " is not WIDTHxHEIGHT");
        if (value < 1 || value > 16384)
            throw Error(std::string(flag) + ": " + quoted(text) + " must be 1..16384 pixels on each side");
        return value;
    };
    return {dimension(w), dimension(h)};
}

std::vector<double> parse_numbers(std::string_view flag, std::string_view text, std::size_t count) {
    std::vector<double> values;
    std::size_t start = 0;
    while (start <= text.size()) {
        auto comma = text.find(',', start);
        auto part = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
        values.push_back(parse_double(flag, part));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    if (values.size() != count)
        throw Error(std::string(flag) + ": " + quoted(text) + " needs " + std::to_string(count) +
                    " comma-separated numbers");
    return values;
}

Args::Args(std::span<const std::string_view> args) {
    for (auto a : args) items_.push_back({std::string(a)});
}

Args::Args(int argc, char** argv, int first) {
    for (int i = first; i < argc; ++i) items_.push_back({argv[i]});
}

bool Args::flag(std::string_view name) {
    bool found = false;
    for (auto& item : items_) {
        if (!item.used && item.text == name) {
            if (found) throw Error(std::string(name) + ": given twice");
            item.used = found = true;
        }
    }
    return found;
}

std::optional<std::string> Args::value(std::string_view name) {
    std::optional<std::string> result;
    for (std::size_t i = 0; i < items_.size(); ++i) {
        auto& item = items_[i];
        if (item.used) continue;
        std::optional<std::string> found;
        if (item.text == name) {
            if (i + 1 >= items_.size() || items_[i + 1].used)
                throw Error(std::string(name) + ": needs a value");
            item.used = items_[i + 1].used = true;
            found = items_[i + 1].text;
        } else if (item.text.size() > name.size() && item.text.compare(0, name.size(), name) == 0 &&
                   item.text[name.size()] == '=') {
            item.used = true;
            found = item.text.substr(name.size() + 1);
        }
        if (found) {
            if (result) throw Error(std::string(name) + ": given twice");
            result = std::move(found);
        }
    }
    return result;
}

std::string Args::value_or(std::string_view name, std::string fallback) {
    auto v = value(name);
    return v ? *v : std::move(fallback);
}

std::optional<std::string> Args::positional() {
    for (; next_positional_ < items_.size(); ++next_positional_) {
        auto& item = items_[next_positional_];
        if (item.used) continue;
        if (item.text.size() >= 2 && item.text.compare(0, 2, "--") == 0) continue;
        item.used = true;
        ++next_positional_;
        return item.text;
    }
    return std::nullopt;
}

void Args::finish() const {
    for (auto& item : items_)
        if (!item.used)
            throw Error(item.text.compare(0, 2, "--") == 0 ? "unknown option " + quoted(item.text)
                                                           : "unexpected argument " + quoted(item.text));
}

}  // namespace sinew::cli
