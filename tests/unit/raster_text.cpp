// The built-in bitmap font: glyphs have ink where their pattern says, text is measured and drawn
// at its scale, clipped to the image, leaving the background alone.
#include <sinew/raster/text.hpp>

#include <gtest/gtest.h>

#include <string>

namespace {

using namespace sinew::raster;

int ink_count(char c) {
    int n = 0;
    for (int row = 0; row < 9; ++row)
        for (int col = 0; col < glyph_width; ++col) n += glyph_ink(c, col, row) ? 1 : 0;
    return n;
}

TEST(RasterText, GlyphsHaveTheirShape) {
    EXPECT_EQ(ink_count(' '), 0);
    // 'I' is a bar with serifs: the middle column inked top to bottom.
    for (int row = 0; row < glyph_ascent; ++row) EXPECT_TRUE(glyph_ink('I', 2, row)) << row;
    // '-' is one row; '.' sits on the baseline; 'g' and 'p' reach below it.
    EXPECT_EQ(ink_count('-'), 5);
    EXPECT_TRUE(glyph_ink('.', 1, 6));
    EXPECT_FALSE(glyph_ink('.', 1, 2));
    EXPECT_TRUE(glyph_ink('p', 0, 8));
    EXPECT_TRUE(glyph_ink('g', 1, 8));
    EXPECT_FALSE(glyph_ink('A', 0, 7));
    // Every printable glyph but the space has ink, and no two digits are alike.
    for (char c = 33; c < 127; ++c) EXPECT_GT(ink_count(c), 0) << c;
    for (char a = '0'; a <= '9'; ++a)
        for (char b = char(a + 1); b <= '9'; ++b) {
            bool differ = false;
            for (int row = 0; row < 9; ++row)
                for (int col = 0; col < glyph_width; ++col) differ |= glyph_ink(a, col, row) != glyph_ink(b, col, row);
            EXPECT_TRUE(differ) << a << " and " << b;
        }
    // Outside 32..126: drawn as '?'.
    EXPECT_EQ(glyph_ink('\x01', 1, 0), glyph_ink('?', 1, 0));
}

TEST(RasterText, MeasuresAndDrawsAtScale) {
    EXPECT_EQ(text_width("", 1), 0);
    EXPECT_EQ(text_width("A", 1), glyph_width);
    EXPECT_EQ(text_width("AB", 3), (2 * glyph_advance - 1) * 3);
    EXPECT_EQ(text_width("ABC\nD", 1), text_width("ABC", 1));
    EXPECT_EQ(text_height("a\nb", 2), 2 * line_height * 2);

    Image image(64, 32);
    const Color red{255, 0, 0, 255};
    EXPECT_EQ(draw_text(image, 4, 4, "H", red, 2), glyph_width * 2);
    // 'H' at scale 2: its left bar is two pixels wide, its middle row joins the bars, the
    // space between the bars above the middle stays clear.
    for (int y = 4; y < 4 + glyph_ascent * 2; ++y) {
        EXPECT_EQ(get_pixel(image, 4, y), red) << y;
        EXPECT_EQ(get_pixel(image, 5, y), red) << y;
        EXPECT_EQ(get_pixel(image, 4 + 8, y), red) << y;
    }
    EXPECT_EQ(get_pixel(image, 4 + 4, 4 + 3 * 2), red);
    EXPECT_EQ(get_pixel(image, 4 + 4, 4), (Color{0, 0, 0, 0}));
    // Clipped at the edges without touching memory outside (ASan would say).
    draw_text(image, 60, 28, "WWW", red, 4);
    draw_text(image, -20, -20, "WWW", red, 4);
    EXPECT_EQ(draw_text(image, 0, 0, "x", red, 0), 0);
}

}  // namespace
