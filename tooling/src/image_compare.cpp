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

std::string thresholds_problem(const CompareThresholds& t) {
    if (!(t.fail >= 0.0 && t.fail <= 1.0)) return "fail must be 0..1 (a pixel's largest channel difference)";
    if (!(t.fail_percent >= 0.0 && t.fail_percent <= 100.0)) return "fail_percent must be 0..100";
    if (!(t.hard_fail >= 0.0 && t.hard_fail <= 1.0)) return "hard_fail must be 0..1";
    return {};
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

raster::Color difference_color(double error, const CompareThresholds& t) {
    auto mix = [](raster::Color a, raster::Color b, double f) {
        f = std::clamp(f, 0.0, 1.0);
        auto m = [f](std::uint8_t x, std::uint8_t y) { return std::uint8_t(std::lround(x + (y - x) * f)); };
        return raster::Color{m(a.r, b.r), m(a.g, b.g), m(a.b, b.b), 255};
    };
    if (error <= t.fail) return mix({20, 40, 120}, {70, 150, 255}, t.fail > 0 ? error / t.fail : 1.0);
    if (error > t.hard_fail) return {255, 0, 255, 255};
    const double f = t.hard_fail > t.fail ? (error - t.fail) / (t.hard_fail - t.fail) : 1.0;
    return f < 0.5 ? mix({255, 235, 0}, {255, 130, 0}, f * 2.0) : mix({255, 130, 0}, {230, 0, 0}, f * 2.0 - 1.0);
}

Image difference_image(const Image& actual, const Image& expected, const CompareThresholds& thresholds) {
    if (actual.width != expected.width || actual.height != expected.height) throw Error("difference: sizes differ");
    Image d(actual.width, actual.height);
    for (std::size_t i = 0; i < actual.rgba.size(); i += 4) {
        int levels = 0;
        for (int c = 0; c < 4; ++c) levels = std::max(levels, std::abs(int(actual.rgba[i + c]) - int(expected.rgba[i + c])));
        raster::Color color;
        if (levels == 0) {
            const std::uint8_t* e = &expected.rgba[i];
            const auto grey = std::uint8_t(0.3 * (0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2]));
            color = {grey, grey, grey, 255};
        } else {
            color = difference_color(levels / 255.0, thresholds);
        }
        d.rgba[i] = color.r;
        d.rgba[i + 1] = color.g;
        d.rgba[i + 2] = color.b;
        d.rgba[i + 3] = 255;
    }
    return d;
}

}  // namespace sinew::tooling
