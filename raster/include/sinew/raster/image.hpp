#pragma once
// 8-bit RGBA pixels in memory, rows top to bottom (the first row is the top of the picture),
// straight alpha. GL-free and file-free: the engine reads and writes them (engine/image.hpp),
// the software rasterizer draws into them.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sinew::raster {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4

    Image() = default;
    // A size that is zero or negative either way makes an empty (0x0) image.
    Image(int w, int h)
        : width(w > 0 && h > 0 ? w : 0), height(w > 0 && h > 0 ? h : 0), rgba(std::size_t(width) * std::size_t(height) * 4, 0) {}

    bool empty() const { return width <= 0 || height <= 0; }
    std::uint8_t* pixel(int x, int y) { return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4; }
    const std::uint8_t* pixel(int x, int y) const { return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4; }
};

}  // namespace sinew::raster
