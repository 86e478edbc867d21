#include <sinew/engine/image.hpp>
#include <sinew/animation/error.hpp>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/filesystem.h>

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

}  // namespace

namespace {

Image read_buffer(OIIO::ImageBuf& buffer, const std::string& name) {
    if (!buffer.read(0, 0, true, OIIO::TypeDesc::UINT8)) throw Error("image: " + name + ": " + buffer.geterror());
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
    if (!std::filesystem::is_regular_file(path, ec)) throw Error("image: " + path.string() + ": no such file");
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
    // Write beside the target and rename, so a failure never leaves a half-written file.
    auto temporary = path;
    temporary += ".partial" + path.extension().string();
    OIIO::ImageBuf buffer = to_buffer(image);
    if (!buffer.write(temporary.string())) {
        std::error_code ec;
        std::filesystem::remove(temporary, ec);
        throw Error("image: " + path.string() + ": " + buffer.geterror());
    }
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        throw Error("image: " + path.string() + ": " + ec.message());
    }
}

ImageComparison compare_images(const Image& actual, const Image& expected, double fail_threshold) {
    if (actual.width != expected.width || actual.height != expected.height)
        throw Error("compare: sizes differ (" + std::to_string(actual.width) + "x" + std::to_string(actual.height) +
                    " against " + std::to_string(expected.width) + "x" + std::to_string(expected.height) + ")");
    auto a = to_buffer(actual), b = to_buffer(expected);
    auto result = OIIO::ImageBufAlgo::compare(a, b, float(fail_threshold), float(fail_threshold));
    ImageComparison c;
    c.max_error = result.maxerror;
    c.mean_error = result.meanerror;
    c.psnr = result.PSNR;
    c.failing_pixels = result.nfail;
    c.pixels = std::size_t(actual.width) * actual.height;
    c.max_x = result.maxx;
    c.max_y = result.maxy;
    return c;
}

ImageComparison compare_images(const Image& actual, const Image& expected, const CompareThresholds& thresholds) {
    return compare_images(actual, expected, thresholds.fail);
}

double failing_percent(const ImageComparison& c) {
    return c.pixels ? 100.0 * double(c.failing_pixels) / double(c.pixels) : 0.0;
}

bool passes(const ImageComparison& c, const CompareThresholds& t) {
    return failing_percent(c) <= t.fail_percent && c.max_error <= t.hard_fail;
}

Image contact_sheet(const std::vector<Image>& images, int columns, int cell_width) {
    if (images.empty() || columns < 1 || cell_width < 1) throw Error("contact sheet: nothing to lay out");
    const int gap = 4;
    const int cell_height = std::max(1, cell_width * images.front().height / std::max(1, images.front().width));
    const int count = int(images.size());
    const int cols = std::min(columns, count), rows = (count + cols - 1) / cols;
    Image sheet(gap + cols * (cell_width + gap), gap + rows * (cell_height + gap));
    for (std::size_t i = 0; i < sheet.rgba.size(); i += 4) {
        sheet.rgba[i] = sheet.rgba[i + 1] = sheet.rgba[i + 2] = 32;
        sheet.rgba[i + 3] = 255;
    }
    for (int k = 0; k < count; ++k) {
        const Image& image = images[std::size_t(k)];
        if (image.empty()) continue;
        // Fit inside the cell, keeping the image's own aspect.
        const double scale = std::min(double(cell_width) / image.width, double(cell_height) / image.height);
        const int w = std::max(1, int(image.width * scale)), h = std::max(1, int(image.height * scale));
        OIIO::ImageBuf source = to_buffer(image);
        OIIO::ImageBuf scaled = OIIO::ImageBufAlgo::resize(source, "", 0, OIIO::ROI(0, w, 0, h, 0, 1, 0, 4));
        std::vector<std::uint8_t> pixels(std::size_t(w) * h * 4);
        scaled.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 4), OIIO::TypeDesc::UINT8, pixels.data());
        const int x0 = gap + (k % cols) * (cell_width + gap) + (cell_width - w) / 2;
        const int y0 = gap + (k / cols) * (cell_height + gap) + (cell_height - h) / 2;
        for (int y = 0; y < h; ++y)
            std::copy_n(pixels.data() + std::size_t(y) * w * 4, std::size_t(w) * 4, sheet.pixel(x0, y0 + y));
    }
    return sheet;
}

Image difference_image(const Image& a, const Image& b, float scale) {
    if (a.width != b.width || a.height != b.height) throw Error("difference: sizes differ");
    Image d(a.width, a.height);
    for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
            float delta = std::abs(float(a.rgba[i + c]) - float(b.rgba[i + c])) * scale;
            d.rgba[i + c] = std::uint8_t(std::min(255.0f, delta));
        }
        d.rgba[i + 3] = 255;
    }
    return d;
}

}  // namespace sinew::engine
