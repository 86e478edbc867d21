#pragma once
// Image files through OpenImageIO: the format follows the extension (PNG, JPEG, TGA, EXR, ...).
// All throw sinew::Error naming the file. save_image writes to a temporary file beside the
// target and renames it, so a failure never leaves a half-written image.
#include <sinew/raster/image.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace sinew::engine {

using raster::Image;

Image load_image(const std::filesystem::path& path);
void save_image(const Image& image, const std::filesystem::path& path);
// An image file held in memory (a texture embedded in a model file); `format` is the file
// type's extension, e.g. "png" or "jpg". `name` is only for the error message.
Image decode_image(const std::uint8_t* bytes, std::size_t size, const std::string& format, const std::string& name);

}  // namespace sinew::engine
