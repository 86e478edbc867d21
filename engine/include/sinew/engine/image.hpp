#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sinew::engine {

// 8-bit RGBA pixels, rows top to bottom (the first row is the top of the picture).
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4, 0) {}

    bool empty() const { return width <= 0 || height <= 0; }
    std::uint8_t* pixel(int x, int y) { return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4; }
    const std::uint8_t* pixel(int x, int y) const { return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4; }
};

// Through OpenImageIO; the format follows the extension (PNG, JPEG, TGA, EXR, ...).
// Both throw sinew::Error naming the file. save_image writes to a temporary file beside
// the target and renames it, so a failure never leaves a half-written image.
Image load_image(const std::filesystem::path& path);
void save_image(const Image& image, const std::filesystem::path& path);
// An image file held in memory (a texture embedded in a model file); `format` is the file
// type's extension, e.g. "png" or "jpg". `name` is only for the error message.
Image decode_image(const std::uint8_t* bytes, std::size_t size, const std::string& format, const std::string& name);

// ImageBufAlgo::compare on values in [0, 1]; a pixel fails when any channel differs by more
// than fail_threshold.
struct ImageComparison {
    double max_error = 0;
    double mean_error = 0;
    double psnr = 0;
    std::size_t failing_pixels = 0;
    std::size_t pixels = 0;
    int max_x = 0, max_y = 0;
};
ImageComparison compare_images(const Image& actual, const Image& expected, double fail_threshold);

// idiff's verdict: at most fail_percent of the pixels fail, and none is off by more than
// hard_fail. `sinew compare`, `sinew validate` and the golden tests all decide with this.
struct CompareThresholds {
    double fail = 1.0 / 255.0;
    double fail_percent = 0.0;
    double hard_fail = 1.0;
};
ImageComparison compare_images(const Image& actual, const Image& expected, const CompareThresholds& thresholds);
bool passes(const ImageComparison& comparison, const CompareThresholds& thresholds);
double failing_percent(const ImageComparison& comparison);

// Images in a grid, each scaled to fit a cell of cell_width (height kept in proportion to the
// first image), on a dark background with a gap between cells.
Image contact_sheet(const std::vector<Image>& images, int columns, int cell_width);

// Per-pixel absolute difference, scaled so small errors are visible.
Image difference_image(const Image& a, const Image& b, float scale = 8.0f);

}  // namespace sinew::engine
