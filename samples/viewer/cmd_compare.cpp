// sinew compare A.png B.png: OpenImageIO's compare with idiff's three thresholds.
#include "commands.hpp"

#include <sinew/engine/image.hpp>
#include <sinew/tooling/image_compare.hpp>

#include <cstdio>

namespace sinew::viewer {

int compare_command(cli::Args& args) {
    tooling::CompareThresholds t;
    t.fail = cli::parse_double("--fail", args.value_or("--fail", "0.004"));
    t.fail_percent = cli::parse_double("--fail-percent", args.value_or("--fail-percent", "0"));
    t.hard_fail = cli::parse_double("--hard-fail", args.value_or("--hard-fail", "1"));
    auto diff_path = args.value("--diff");
    auto a_path = args.positional(), b_path = args.positional();
    args.finish();
    if (!a_path || !b_path) throw Error("needs two images: sinew compare A.png B.png");
    if (const std::string problem = tooling::thresholds_problem(t); !problem.empty())
        throw Error("thresholds: " + problem + " (--fail, --fail-percent, --hard-fail)");

    const auto a = engine::load_image(*a_path);
    const auto b = engine::load_image(*b_path);
    const auto c = tooling::compare_images(a, b, t);
    const bool pass = tooling::passes(c, t);
    // The diff first: a path it cannot go to fails before anything is printed.
    if (diff_path) engine::save_image(tooling::difference_image(a, b, t), *diff_path);

    std::printf("max error   %.6f at (%d, %d)\n", c.max_error, c.max_x, c.max_y);
    std::printf("mean error  %.6f\n", c.mean_error);
    std::printf("PSNR        %.2f dB\n", c.psnr);
    std::printf("failing     %zu of %zu pixels (%.4f%%) above %.6f\n", c.failing_pixels, c.pixels,
                tooling::failing_percent(c), t.fail);
    std::printf("%s\n", pass ? "PASS" : "FAIL");
    return pass ? 0 : 1;
}

}  // namespace sinew::viewer
