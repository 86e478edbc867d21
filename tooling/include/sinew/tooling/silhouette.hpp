#pragma once
// How far two same-sized images agree on where something was drawn (inside(colour) says
// where): the software rasterizer's second opinion on a GPU frame. Throws sinew::Error when
// the sizes differ.
#include <sinew/raster/raster.hpp>

#include <cstddef>
#include <functional>

namespace sinew::tooling {

struct SilhouetteOverlap {
    std::size_t both = 0, only_first = 0, only_second = 0;
    // Intersection over union; 1 when both silhouettes are empty.
    double iou() const;
};
SilhouetteOverlap compare_silhouettes(const raster::Image& first, const raster::Image& second,
                                      const std::function<bool(raster::Color)>& inside);

}  // namespace sinew::tooling
