#pragma once
// Text in images: a built-in 5x7 bitmap font (printable ASCII, lowercase descenders two rows
// below), drawn at an integer scale. For labels on diagrams and plots; GL-free and file-free,
// so the reports that use it need no font files.
//
// A glyph cell is glyph_advance x line_height pixels at scale 1: 5 columns of ink, one of space;
// 7 rows above the baseline, 2 below it for descenders. draw_text's (x, y) is the top-left of the
// first cell. Characters outside 32..126 draw as '?'; '\n' starts a new line.
#include <sinew/raster/image.hpp>
#include <sinew/raster/raster.hpp>

#include <string_view>

namespace sinew::raster {

inline constexpr int glyph_width = 5;
inline constexpr int glyph_advance = 6;
inline constexpr int glyph_ascent = 7;
inline constexpr int line_height = 10;

// Width and height in pixels of text at a scale (the longest line; lines times line_height).
int text_width(std::string_view text, int scale = 1);
int text_height(std::string_view text, int scale = 1);

// Draws the ink pixels of text (the background is left as it is); clipped to the image.
// Returns the width drawn (text_width). Scale < 1 draws nothing.
int draw_text(Image& image, int x, int y, std::string_view text, Color color, int scale = 1);

// Whether the ink of glyph c covers column col, row row of its cell (row 0 the top, 0..8).
bool glyph_ink(char c, int col, int row);

}  // namespace sinew::raster
