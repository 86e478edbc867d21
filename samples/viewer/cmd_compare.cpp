// sinew compare A.png B.png: OpenImageIO's compare with idiff's three thresholds.
#include "commands.hpp"

#include <sinew/engine/image.hpp>

#include <cstdio>

namespace sinew::viewer {

int compare_command(cli::Args& args) {
    const double fail = cli::parse_double("--fail", args.value_or("--fail", "0.004"));
    const double fail_percent = cli::parse_double("--fail-percent", args.value_or("--fail-percent", "0"));
    auto hard_text = args.value("--hard-fail");
    auto diff_path = args.value("--diff");
    auto a_path = args.positional(), b_path = args.positional();
    args.finish();
    if (!a_path || !b_path) throw Error("needs two images: sinew compare A.png B.png");
    if (fail < 0) throw Error("--fail: must not be negative");
    if (fail_percent < 0 || fail_percent > 100) throw Error("--fail-percent: must be 0..100");
    const double hard_fail = hard_text ? cli::parse_double("--hard-fail", *hard_text) : 1e30;

    const auto a = engine::load_image(*a_path);
    const auto b = engine::load_image(*b_path);
    const auto c = engine::compare_images(a, b, fail);
    const double failing_percent = 100.0 * double(c.failing_pixels) / double(c.pixels);
    const bool pass = failing_percent <= fail_percent && c.max_error <= hard_fail;

    std::printf("max error   %.6f at (%d, %d)\n", c.max_error, c.max_x, c.max_y);
    std::printf("mean error  %.6f\n", c.mean_error);
    std::printf("PSNR        %.2f dB\n", c.psnr);
    std::printf("failing     %zu of %zu pixels (%.4f%%) above %.6f\n", c.failing_pixels, c.pixels, failing_percent,
                fail);
    std::printf("%s\n", pass ? "PASS" : "FAIL");
    if (diff_path) engine::save_image(engine::difference_image(a, b), *diff_path);
    return pass ? 0 : 1;
}

}  // namespace sinew::viewer
