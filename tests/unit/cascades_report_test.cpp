// `sinew cascades`: the JSON parses and says what compute_cascades says, both from the function
// and from the command itself; the diagram draws the cascades in their colours.
#include <sinew/shadows/cascade_colors.hpp>
#include <sinew/shadows/cascade_report.hpp>
#include <sinew/shadows/cascades.hpp>

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace {

using namespace sinew::shadows;

// A minimal JSON reader: objects, arrays, numbers, strings; enough to check the command's output.
struct Json {
    std::variant<double, std::string, std::vector<Json>, std::map<std::string, Json>> value;
    const Json& operator[](const std::string& key) const { return std::get<3>(value).at(key); }
    const Json& operator[](std::size_t i) const { return std::get<2>(value).at(i); }
    std::size_t size() const { return value.index() == 2 ? std::get<2>(value).size() : std::get<3>(value).size(); }
    double number() const { return std::get<0>(value); }
};

class Reader {
public:
    explicit Reader(std::string text) : text_(std::move(text)) {}
    Json document() {
        Json j = parse();
        skip();
        if (pos_ != text_.size()) throw std::runtime_error("trailing text at " + std::to_string(pos_));
        return j;
    }

private:
    void skip() {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }
    void expect(char c) {
        skip();
        if (pos_ >= text_.size() || text_[pos_] != c) throw std::runtime_error(std::string("expected ") + c);
        ++pos_;
    }
    bool peek(char c) {
        skip();
        return pos_ < text_.size() && text_[pos_] == c;
    }
    std::string string() {
        expect('"');
        const std::size_t end = text_.find('"', pos_);
        if (end == std::string::npos) throw std::runtime_error("unterminated string");
        std::string s = text_.substr(pos_, end - pos_);
        pos_ = end + 1;
        return s;
    }
    Json parse() {
        skip();
        Json j;
        if (peek('{')) {
            expect('{');
            std::map<std::string, Json> object;
            if (!peek('}')) do {
                    std::string key = string();
                    expect(':');
                    if (!object.emplace(key, parse()).second) throw std::runtime_error("duplicate key " + key);
                } while (peek(',') && (expect(','), true));
            expect('}');
            j.value = std::move(object);
        } else if (peek('[')) {
            expect('[');
            std::vector<Json> array;
            if (!peek(']')) do
                    array.push_back(parse());
                while (peek(',') && (expect(','), true));
            expect(']');
            j.value = std::move(array);
        } else if (peek('"')) {
            j.value = string();
        } else {
            std::size_t used = 0;
            j.value = std::stod(text_.substr(pos_), &used);
            pos_ += used;
        }
        return j;
    }
    std::string text_;
    std::size_t pos_ = 0;
};

void expect_matches(const Json& json, const CascadeSet& set) {
    ASSERT_EQ(json.size(), 2u) << "exactly splits and cascades";
    ASSERT_EQ(json["splits"].size(), std::size_t(set.count) + 1);
    for (int i = 0; i <= set.count; ++i)
        EXPECT_NEAR(json["splits"][std::size_t(i)].number(), set.splits[std::size_t(i)], 1e-6 * set.splits[std::size_t(i)]);
    ASSERT_EQ(json["cascades"].size(), std::size_t(set.count));
    for (int i = 0; i < set.count; ++i) {
        const Json& c = json["cascades"][std::size_t(i)];
        const Cascade& expected = set.cascades[std::size_t(i)];
        ASSERT_EQ(c.size(), 4u);
        EXPECT_NEAR(c["near"].number(), expected.near, 1e-6 * expected.near);
        EXPECT_NEAR(c["far"].number(), expected.far, 1e-6 * expected.far);
        EXPECT_NEAR(c["texel_world_size"].number(), expected.texel_world_size, 1e-6 * expected.texel_world_size);
        ASSERT_EQ(c["light_view_proj"].size(), 16u);
        for (int k = 0; k < 16; ++k)  // column-major: element k is column k / 4, row k % 4
            EXPECT_NEAR(c["light_view_proj"][std::size_t(k)].number(), expected.light_view_proj[k / 4][k % 4],
                        1e-6 + 1e-6 * std::abs(expected.light_view_proj[k / 4][k % 4]));
    }
}

CascadeSet command_cascades(float near_plane, float far_plane, int count, float lambda) {
    CascadeCamera camera;  // the command's: at the origin looking down -Z
    camera.near_plane = near_plane;
    camera.far_plane = far_plane;
    camera.fov_y_degrees = 60;
    camera.aspect = 1.7777778f;
    CascadeSettings s;
    s.count = count;
    s.lambda = lambda;
    s.resolution = 2048;
    return compute_cascades(s, camera, {-0.4f, -1.0f, -0.3f});
}

TEST(CascadeReport, JsonParsesAndMatchesTheMath) {
    const CascadeSet set = command_cascades(1, 1000, 3, 1);
    const Json json = Reader(cascades_json(set)).document();
    expect_matches(json, set);
    EXPECT_NEAR(json["splits"][1].number(), 10.0, 1e-4);
}

#ifdef SINEW_COMMAND
std::string run(const std::string& command, int& status) {
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    std::string out;
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe.get())) > 0) out.append(buffer, n);
    status = pclose(pipe.release());
    return out;
}

// The build that has these tests has the command (tests/CMakeLists.txt): a missing binary fails.
std::filesystem::path sinew_binary() { return SINEW_COMMAND; }

TEST(CascadeReport, CommandJsonMatchesTheMath) {
    const auto binary = sinew_binary();
    ASSERT_TRUE(std::filesystem::exists(binary)) << "no " << binary;
    int status = 0;
    const std::string out =
        run(binary.string() + " cascades --near 0.5 --far 250 --count 4 --lambda 0.8 --json", status);
    ASSERT_EQ(status, 0) << out;
    expect_matches(Reader(out).document(), command_cascades(0.5f, 250, 4, 0.8f));
}

TEST(CascadeReport, CommandRejectsBadInputWithOneLine) {
    const auto binary = sinew_binary();
    ASSERT_TRUE(std::filesystem::exists(binary)) << "no " << binary;
    for (const char* args : {"--near 0", "--near 5 --far 2", "--count 0", "--count 9", "--lambda 1.5",
                             "--resolution 8", "--light-dir 0,0,0", "--fov 190", "--near x"}) {
        int status = 0;
        const std::string err = run(binary.string() + " cascades " + args + " 2>&1 >/dev/null", status);
        EXPECT_NE(status, 0) << args;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
        EXPECT_EQ(err.rfind("sinew cascades: ", 0), 0u) << err;
    }
}
#endif  // SINEW_COMMAND

TEST(CascadeReport, DiagramDrawsEveryCascadeInItsColour) {
    const CascadeSet set = command_cascades(0.5f, 60, 4, 0.7f);
    CascadeCamera camera;
    camera.near_plane = 0.5f;
    camera.far_plane = 60;
    camera.aspect = 1.7777778f;
    const sinew::raster::Image image = cascade_diagram(set, camera, 400, 400);
    for (int i = 0; i < set.count; ++i) {
        int found = 0;
        // The light boxes are drawn at 3/4 of the cascade colour (split planes at full colour).
        const glm::vec3 c = glm::round(glm::clamp(cascade_colors[std::size_t(i)] * 0.75f, 0.0f, 1.0f) * 255.0f) / 255.0f;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const auto* p = image.pixel(x, y);
                if (std::abs(p[0] - c.r * 255) < 2 && std::abs(p[1] - c.g * 255) < 2 && std::abs(p[2] - c.b * 255) < 2)
                    ++found;
            }
        EXPECT_GT(found, 10) << "cascade " << i << "'s light box";
    }
    // The camera (at the origin, looking down -Z) sits below the middle: far is up the image.
    const auto* eye_row = image.pixel(image.width / 2, image.height - 1);
    EXPECT_EQ(eye_row[0], 24);
}

}  // namespace
