#pragma once
// Image comparison for tests and tools (`sinew compare`, `sinew validate`, the golden tests):
// OpenImageIO's ImageBufAlgo::compare, idiff's verdict, difference images and contact sheets.
// Not part of the runtime: only the sinew command and the tests link sinew_tooling.
#include <sinew/raster/image.hpp>
#include <sinew/raster/raster.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace sinew::tooling {

using raster::Image;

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
// hard_fail.
struct CompareThresholds {
    double fail = 1.0 / 255.0;
    double fail_percent = 0.0;
    double hard_fail = 1.0;
};
// What is wrong with the thresholds (fail and hard_fail outside 0..1, fail_percent outside
// 0..100, or not numbers), or empty.
std::string thresholds_problem(const CompareThresholds& thresholds);
ImageComparison compare_images(const Image& actual, const Image& expected, const CompareThresholds& thresholds);
bool passes(const ImageComparison& comparison, const CompareThresholds& thresholds);
double failing_percent(const ImageComparison& comparison);

// Images in a grid, each scaled to fit a cell of cell_width (height kept in proportion to the
// first image), on a dark background with a gap between cells.
Image contact_sheet(const std::vector<Image>& images, int columns, int cell_width);

// A heat map of where actual differs from expected, on the comparison's own scale: a pixel's
// error is its largest channel difference (0..1, as compare_images counts it). Equal pixels show
// the expected image dimmed to at most 30% grey, so the differences sit in their place; errors
// up to thresholds.fail are blue (tolerated), errors past it run from yellow at fail to red at
// hard_fail, and errors past hard_fail are magenta. A one-level difference is as visible as a
// missing object, and the colour says which side of each threshold it is on.
Image difference_image(const Image& actual, const Image& expected, const CompareThresholds& thresholds);

// The colour difference_image gives an error (0..1); the legend of a report samples it.
raster::Color difference_color(double error, const CompareThresholds& thresholds);

}  // namespace sinew::tooling
