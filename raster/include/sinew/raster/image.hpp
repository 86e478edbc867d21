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
    Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4, 0) {}

    bool empty() const { return width <= 0 || height <= 0; }
    std::uint8_t* pixel(int x, int y) { return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4; }
    const std::uint8_t* pixel(int x, int y) const { return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4; }
};

}  // namespace sinew::raster
