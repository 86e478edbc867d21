#include <sinew/animation/error.hpp>
#include <sinew/tooling/silhouette.hpp>

#include <string>

namespace sinew::tooling {

using raster::get_pixel;

double SilhouetteOverlap::iou() const {
    const std::size_t either = both + only_first + only_second;
    return either == 0 ? 1.0 : double(both) / double(either);
}

SilhouetteOverlap compare_silhouettes(const raster::Image& first, const raster::Image& second,
                                      const std::function<bool(raster::Color)>& inside) {
    if (first.width != second.width || first.height != second.height)
        throw Error("compare_silhouettes(): " + std::to_string(first.width) + "x" + std::to_string(first.height) +
                    " against " + std::to_string(second.width) + "x" + std::to_string(second.height));
    SilhouetteOverlap overlap;
    for (int y = 0; y < first.height; ++y)
        for (int x = 0; x < first.width; ++x) {
            const bool a = inside(get_pixel(first, x, y)), b = inside(get_pixel(second, x, y));
            overlap.both += a && b;
            overlap.only_first += a && !b;
            overlap.only_second += b && !a;
        }
    return overlap;
}

}  // namespace sinew::tooling
