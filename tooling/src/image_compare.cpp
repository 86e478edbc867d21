#include <sinew/animation/error.hpp>
#include <sinew/tooling/image_compare.hpp>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace sinew::tooling {

namespace {

// Straight alpha, as Image holds it.
OIIO::ImageBuf buffer_of(const Image& image) {
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    return OIIO::ImageBuf(spec, const_cast<std::uint8_t*>(image.rgba.data()));
}

}  // namespace

ImageComparison compare_images(const Image& actual, const Image& expected, double fail_threshold) {
    if (actual.width != expected.width || actual.height != expected.height)
        throw Error("compare: sizes differ (" + std::to_string(actual.width) + "x" + std::to_string(actual.height) +
                    " against " + std::to_string(expected.width) + "x" + std::to_string(expected.height) + ")");
    auto a = buffer_of(actual), b = buffer_of(expected);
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
        OIIO::ImageBuf source = buffer_of(image);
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

}  // namespace sinew::tooling
