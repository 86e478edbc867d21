#include <sinew/engine/image.hpp>
#include <sinew/raster/raster.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace {

using sinew::raster::Color;
using sinew::raster::Image;
using Pixels = std::vector<std::pair<int, int>>;

Pixels line_pixels(glm::ivec2 a, glm::ivec2 b) {
    Pixels out;
    sinew::raster::for_each_line_pixel(a, b, [&](int x, int y) { out.emplace_back(x, y); });
    return out;
}

std::set<std::pair<int, int>> as_set(const Pixels& p) { return {p.begin(), p.end()}; }

// (13,20)-(80,40): dx = 67, dy = 20. y = 20 + round((x - 13) * 20 / 67); 40 (x - 13) is even
// and 67 odd, so no x is a tie. y becomes 21 once (x - 13) * 20 / 67 > 1/2, i.e. x - 13 > 1.675
// (x = 15); 22 once x - 13 > 5.025 (x = 19); 23 once > 8.375 (x = 22); ... The runs, as
// {y, first x, last x}, are 2,4,3,3,4,3,3,... pixels long and read the same backwards.
const int handbook_runs[][3] = {
    {20, 13, 14}, {21, 15, 18}, {22, 19, 21}, {23, 22, 24}, {24, 25, 28}, {25, 29, 31}, {26, 32, 34},
    {27, 35, 38}, {28, 39, 41}, {29, 42, 44}, {30, 45, 48}, {31, 49, 51}, {32, 52, 54}, {33, 55, 58},
    {34, 59, 61}, {35, 62, 64}, {36, 65, 68}, {37, 69, 71}, {38, 72, 74}, {39, 75, 78}, {40, 79, 80},
};

Pixels handbook_first_line() {
    Pixels out;
    for (const auto& run : handbook_runs)
        for (int x = run[1]; x <= run[2]; ++x) out.emplace_back(x, run[0]);
    return out;
}

// The handbook's second attempt: one pixel per x, no steep case, no reordering.
Pixels handbook_x_loop(int x0, int y0, int x1, int y1) {
    Pixels out;
    for (int x = x0; x <= x1; x++) {
        float t = float(x - x0) / float(x1 - x0);
        int y = int(float(y0) * (1.0f - t) + float(y1) * t);
        out.emplace_back(x, y);
    }
    return out;
}

void expect_gapless(const Pixels& p, glm::ivec2 a, glm::ivec2 b) {
    const int dx = std::abs(b.x - a.x), dy = std::abs(b.y - a.y);
    ASSERT_EQ(p.size(), std::size_t(std::max(dx, dy) + 1)) << a.x << "," << a.y << " " << b.x << "," << b.y;
    EXPECT_TRUE(as_set(p).count({a.x, a.y}) && as_set(p).count({b.x, b.y}));
    const bool steep = dy > dx;
    for (std::size_t i = 1; i < p.size(); ++i) {
        const int major = steep ? p[i].second - p[i - 1].second : p[i].first - p[i - 1].first;
        const int minor = steep ? p[i].first - p[i - 1].first : p[i].second - p[i - 1].second;
        ASSERT_EQ(major, 1) << "step " << i;
        ASSERT_LE(std::abs(minor), 1) << "step " << i;
    }
}

TEST(RasterLines, HandbookFirstLineMatchesHandList) {
    EXPECT_EQ(line_pixels({13, 20}, {80, 40}), handbook_first_line());
}

TEST(RasterLines, HandbookSecondLineIsTheFirstTransposed) {
    // (20,13)-(40,80) swaps x and y of the first line, so its pixels are the first's swapped.
    Pixels expected;
    for (auto [x, y] : handbook_first_line()) expected.emplace_back(y, x);
    EXPECT_EQ(line_pixels({20, 13}, {40, 80}), expected);
}

TEST(RasterLines, HandbookThirdLineIsTheFirstReversed) {
    EXPECT_EQ(line_pixels({80, 40}, {13, 20}), handbook_first_line());
}

TEST(RasterLines, FixedVersionDrawsTheLinesTheHandbookAttemptBreaks) {
    // The handbook's x loop: the steep line gets one pixel per column (holes in 47 of its 68
    // rows), the reversed line none at all.
    const Pixels steep = handbook_x_loop(20, 13, 40, 80);
    EXPECT_EQ(steep.size(), 21u);
    std::set<int> rows;
    for (auto p : steep) rows.insert(p.second);
    EXPECT_EQ(rows.size(), 21u);
    EXPECT_TRUE(handbook_x_loop(80, 40, 13, 20).empty());

    Image image(100, 100);
    const Color red{255, 0, 0, 255};
    sinew::raster::draw_line(image, {20, 13}, {40, 80}, red);
    int steep_rows = 0;
    for (int y = 13; y <= 80; ++y) {
        int lit = 0;
        for (int x = 0; x < 100; ++x) lit += sinew::raster::get_pixel(image, x, y) == red;
        steep_rows += lit == 1;
    }
    EXPECT_EQ(steep_rows, 68);
    Image reversed(100, 100);
    sinew::raster::draw_line(reversed, {80, 40}, {13, 20}, red);
    for (auto [x, y] : handbook_first_line()) EXPECT_EQ(sinew::raster::get_pixel(reversed, x, y), red);
}

TEST(RasterLines, GaplessInAllOctants) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> coord(-60, 60);
    for (int i = 0; i < 5000; ++i) {
        const glm::ivec2 a(coord(rng), coord(rng)), b(coord(rng), coord(rng));
        expect_gapless(line_pixels(a, b), a, b);
    }
    for (glm::ivec2 b : {glm::ivec2(10, 0), glm::ivec2(0, 10), glm::ivec2(-10, 0), glm::ivec2(0, -10),
                         glm::ivec2(7, 7), glm::ivec2(-7, 7), glm::ivec2(7, -7), glm::ivec2(-7, -7)})
        expect_gapless(line_pixels({0, 0}, b), {0, 0}, b);
}

TEST(RasterLines, SameWhicheverEndComesFirst) {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> coord(-40, 40);
    for (int i = 0; i < 5000; ++i) {
        const glm::ivec2 a(coord(rng), coord(rng)), b(coord(rng), coord(rng));
        EXPECT_EQ(as_set(line_pixels(a, b)), as_set(line_pixels(b, a)));
    }
    // Exact ties (2 i |dy| = (2k + 1) dx) stay on the row of the canonical (left / top) end.
    const Pixels tie = {{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}};
    EXPECT_EQ(line_pixels({0, 0}, {4, 2}), tie);
    EXPECT_EQ(as_set(line_pixels({4, 2}, {0, 0})), as_set(tie));
}

TEST(RasterLines, AgreesWithTheClosedForm) {
    // minor = start + sign * ceil((2 i |d minor| - d major) / (2 d major)): round to nearest,
    // ties toward the canonical start; computed in doubles, independently of the error term.
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> coord(-50, 50);
    for (int n = 0; n < 2000; ++n) {
        glm::ivec2 a(coord(rng), coord(rng)), b(coord(rng), coord(rng));
        const bool steep = std::abs(b.y - a.y) > std::abs(b.x - a.x);
        glm::ivec2 ca = steep ? glm::ivec2(a.y, a.x) : a, cb = steep ? glm::ivec2(b.y, b.x) : b;
        if (ca.x > cb.x) std::swap(ca, cb);
        const int dx = cb.x - ca.x, ady = std::abs(cb.y - ca.y), sy = cb.y >= ca.y ? 1 : -1;
        std::set<std::pair<int, int>> expected;
        for (int i = 0; i <= dx; ++i) {
            const int offset = dx == 0 ? 0 : int(std::ceil((2.0 * i * ady - dx) / (2.0 * dx)));
            const int x = ca.x + i, y = ca.y + sy * offset;
            expected.insert(steep ? std::pair(y, x) : std::pair(x, y));
        }
        EXPECT_EQ(as_set(line_pixels(a, b)), expected);
    }
}

TEST(RasterLines, ClippedGivesTheSamePixelsInside) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> coord(-300, 300);
    const glm::ivec2 size(64, 48);
    for (int i = 0; i < 3000; ++i) {
        const glm::ivec2 a(coord(rng), coord(rng)), b(coord(rng), coord(rng));
        Pixels inside;
        for (auto p : line_pixels(a, b))
            if (p.first >= 0 && p.second >= 0 && p.first < size.x && p.second < size.y) inside.push_back(p);
        Pixels clipped;
        sinew::raster::for_each_line_pixel(a, b, size, [&](int x, int y) { clipped.emplace_back(x, y); });
        EXPECT_EQ(as_set(clipped), as_set(inside));
        EXPECT_EQ(clipped.size(), inside.size());
    }
    Image image(8, 8);
    sinew::raster::draw_line(image, {-1000000, 3}, {1000000, 3}, {255, 255, 255, 255});
    for (int x = 0; x < 8; ++x) EXPECT_EQ(sinew::raster::get_pixel(image, x, 3).r, 255);
}

TEST(RasterLines, EndsAtTheIntLimits) {
    constexpr int max = std::numeric_limits<int>::max(), min = std::numeric_limits<int>::min();
    const Pixels tail = line_pixels({max - 5, 0}, {max, 3});
    ASSERT_EQ(tail.size(), 6u);
    EXPECT_EQ(tail.back(), std::pair(max, 3));
    Image image(16, 16);
    sinew::raster::draw_line(image, {min, min}, {max, max}, {255, 255, 255, 255});
    sinew::raster::draw_line(image, {min, max}, {max, min}, {255, 255, 255, 255});
    int lit = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) lit += sinew::raster::get_pixel(image, x, y).r == 255;
    EXPECT_EQ(lit, 16);  // the main diagonal; the other one passes the image's corner
}

TEST(RasterLines, SinglePoint) {
    EXPECT_EQ(line_pixels({5, 6}, {5, 6}), (Pixels{{5, 6}}));
}

TEST(RasterLines, WritesTheHandbookLinesMagnified) {
    // Left: the handbook's x loop (steep line with holes, reversed line missing); right: Bresenham.
    // Row 0 is the top, so the picture is the handbook's upside down.
    const int scale = 5;
    Image image(2 * 100 * scale, 100 * scale);
    auto block = [&](int panel, int x, int y, Color c) {
        for (int j = 0; j < scale - 1; ++j)
            for (int i = 0; i < scale - 1; ++i)
                sinew::raster::set_pixel(image, (panel * 100 + x) * scale + i, y * scale + j, c);
    };
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) sinew::raster::set_pixel(image, x, y, {20, 20, 30, 255});
    const Color white{255, 255, 255, 255}, red{255, 60, 60, 255}, green{60, 255, 60, 255};
    for (auto [x, y] : handbook_x_loop(13, 20, 80, 40)) block(0, x, y, white);
    for (auto [x, y] : handbook_x_loop(20, 13, 40, 80)) block(0, x, y, red);
    for (auto [x, y] : handbook_x_loop(80, 40, 13, 20)) block(0, x, y, green);
    for (auto [x, y] : line_pixels({13, 20}, {80, 40})) block(1, x, y, white);
    for (auto [x, y] : line_pixels({20, 13}, {40, 80})) block(1, x, y, red);
    // The reversed line lands on the first exactly; shown shifted down 10 rows.
    for (auto [x, y] : line_pixels({80, 50}, {13, 30})) block(1, x, y, green);
    sinew::raster::draw_line(image, {100 * scale, 0}, {100 * scale, image.height - 1}, {90, 90, 90, 255});
    std::filesystem::create_directories(SINEW_TEST_OUT);
    const auto path = std::filesystem::path(SINEW_TEST_OUT) / "raster_handbook_lines.png";
    sinew::engine::save_image(image, path);

    // Count each colour per panel (a block is (scale - 1)^2 pixels).
    auto count = [&](int panel, Color c) {
        int n = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = panel * 100 * scale; x < (panel + 1) * 100 * scale; ++x) {
                const auto* p = image.pixel(x, y);
                if (p[0] == c.r && p[1] == c.g && p[2] == c.b) ++n;
            }
        return n / ((scale - 1) * (scale - 1));
    };
    // The handbook's loop: the steep line gets one pixel per column, 21 of its 68 rows (the
    // holes); the reversed line, whose x loop never runs, nothing. Bresenham: all 68 rows,
    // and the reversed line in full (drawn last, nothing covers it).
    EXPECT_EQ(count(0, red), 21);
    EXPECT_EQ(count(0, green), 0);
    EXPECT_GE(count(1, red), 66);  // at most where the green line crosses it
    EXPECT_EQ(count(1, green), 68);
    EXPECT_GT(count(0, white), 60);
    EXPECT_GT(count(1, white), 60);
    // What was written is what was drawn.
    const Image back = sinew::engine::load_image(path);
    ASSERT_EQ(back.width, image.width);
    ASSERT_EQ(back.height, image.height);
    EXPECT_TRUE(back.rgba == image.rgba);
}

}  // namespace
