#include <sinew/tooling/silhouette.hpp>
// compare_silhouettes: counts by hand on two small images.
#include <sinew/raster/raster.hpp>
#include <sinew/animation/error.hpp>

#include <gtest/gtest.h>

namespace {

using namespace sinew::raster;
using namespace sinew::tooling;

bool lit(Color c) { return c.r > 127; }

TEST(Silhouettes, CountsOverlapAndUnion) {
    Image a(4, 2), b(4, 2);
    const Color white{255, 255, 255, 255};
    // a: columns 0-2 of row 0; b: columns 1-3 of row 0 and column 0 of row 1.
    for (int x = 0; x < 3; ++x) set_pixel(a, x, 0, white);
    for (int x = 1; x < 4; ++x) set_pixel(b, x, 0, white);
    set_pixel(b, 0, 1, white);
    const auto o = compare_silhouettes(a, b, lit);
    EXPECT_EQ(o.both, 2u);
    EXPECT_EQ(o.only_first, 1u);
    EXPECT_EQ(o.only_second, 2u);
    EXPECT_DOUBLE_EQ(o.iou(), 2.0 / 5.0);
}

TEST(Silhouettes, EmptyAgainstEmptyIsOneAndSizesMustMatch) {
    EXPECT_DOUBLE_EQ(compare_silhouettes(Image(3, 3), Image(3, 3), lit).iou(), 1.0);
    EXPECT_THROW(compare_silhouettes(Image(3, 3), Image(3, 4), lit), sinew::Error);
}

}  // namespace
