#include <sinew/animation/error.hpp>
#include <sinew/engine/image.hpp>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <system_error>

namespace sinew::engine {

namespace {

OIIO::ImageBuf to_buffer(const Image& image) {
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
    // Image holds straight (unassociated) alpha: PNG's own meaning, and what textures need.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    OIIO::ImageBuf buffer(spec);
    buffer.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, image.rgba.data());
    return buffer;
}

// OpenImageIO's error for a failed read or write: its first line. It stacks one line per layer
// (a truncated PNG gives "Read error: hit end of file", then libpng's words for the same);
// a sinew error is one line.
std::string first_error_line(OIIO::ImageBuf& buffer) {
    std::string why = buffer.geterror();
    why.erase(std::min(why.find('\n'), why.size()));
    return why;
}

Image read_buffer(OIIO::ImageBuf& buffer, const std::string& name) {
    if (!buffer.read(0, 0, true, OIIO::TypeDesc::UINT8)) throw Error("image: " + name + ": " + first_error_line(buffer));
    const auto& spec = buffer.spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw Error("image: " + name + ": empty image");
    Image image(spec.width, spec.height);
    // Grey, grey+alpha and RGB files become RGBA: channels are replicated or alpha set to 1.
    std::vector<std::uint8_t> raw(std::size_t(spec.width) * spec.height * spec.nchannels);
    buffer.get_pixels(OIIO::ROI(0, spec.width, 0, spec.height, 0, 1, 0, spec.nchannels), OIIO::TypeDesc::UINT8,
                      raw.data());
    const int n = spec.nchannels;
    for (std::size_t i = 0, count = std::size_t(spec.width) * spec.height; i < count; ++i) {
        const std::uint8_t* s = raw.data() + i * n;
        std::uint8_t* d = image.rgba.data() + i * 4;
        if (n == 1 || n == 2) {
            d[0] = d[1] = d[2] = s[0];
            d[3] = n == 2 ? s[1] : 255;
        } else {
            d[0] = s[0];
            d[1] = s[1];
            d[2] = s[2];
            d[3] = n >= 4 ? s[3] : 255;
        }
    }
    return image;
}

}  // namespace

Image load_image(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error("image: " + path.string() + ": " +
                    (std::filesystem::is_directory(path, ec) ? "is a folder, not an image" : "no such file"));
    // Keep alpha straight as stored; by default OpenImageIO premultiplies PNG colors on read.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    OIIO::ImageBuf buffer(path.string(), 0, 0, nullptr, &config);
    return read_buffer(buffer, path.string());
}

Image decode_image(const std::uint8_t* bytes, std::size_t size, const std::string& format, const std::string& name) {
    if (!bytes || size == 0) throw Error("image: " + name + ": no data");
    OIIO::Filesystem::IOMemReader reader(const_cast<std::uint8_t*>(bytes), size);
    void* proxy = &reader;
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    // The made-up file name only tells OpenImageIO which reader to use.
    OIIO::ImageBuf buffer("embedded." + (format.empty() ? std::string("png") : format), 0, 0, nullptr, &config);
    return read_buffer(buffer, name);
}

void save_image(const Image& image, const std::filesystem::path& path) {
    if (image.empty() || image.rgba.size() != std::size_t(image.width) * image.height * 4)
        throw Error("image: " + path.string() + ": nothing to save (empty or inconsistent image)");
    // A folder, device or pipe of that name is not replaced by the rename below.
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        throw Error("image: " + path.string() + ": " +
                    (std::filesystem::is_directory(status) ? "is a folder" : "is not a regular file"));
    // Write beside the target and rename, so a failure never leaves a half-written file.
    auto temporary = path;
    temporary += ".partial" + path.extension().string();
    OIIO::ImageBuf buffer = to_buffer(image);
    if (!buffer.write(temporary.string())) {
        std::string why = first_error_line(buffer);
        if (why.empty()) {
            const auto folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
            why = std::filesystem::is_directory(folder, ec) ? "cannot be written there"
                                                             : "its folder " + folder.string() + " does not exist";
        }
        std::filesystem::remove(temporary, ec);
        throw Error("image: " + path.string() + ": " + why);
    }
    std::filesystem::rename(temporary, path, ec);
    if (ec) {
        const std::string why = ec.message();
        std::filesystem::remove(temporary, ec);
        throw Error("image: " + path.string() + ": " + why);
    }
}

}  // namespace sinew::engine
