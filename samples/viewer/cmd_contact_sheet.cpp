// sinew contact-sheet OUT.png IMAGE... : the images in a grid, for looking at many frames at once.
#include "commands.hpp"

#include <sinew/engine/image.hpp>
#include <sinew/tooling/image_compare.hpp>

#include <cmath>
#include <vector>

namespace sinew::viewer {

int contact_sheet_command(cli::Args& args) {
    const auto columns_text = args.value("--columns");
    const int cell = cli::parse_int("--cell", args.value_or("--cell", "320"), 16, 4096);
    const auto out = args.positional();
    std::vector<raster::Image> images;
    while (auto path = args.positional()) images.push_back(engine::load_image(*path));
    args.finish();
    if (!out || images.empty()) throw Error("needs an output and at least one image: sinew contact-sheet OUT.png IMAGE...");
    const int columns = columns_text ? cli::parse_int("--columns", *columns_text, 1, 64)
                                     : int(std::ceil(std::sqrt(double(images.size()))));
    engine::save_image(tooling::contact_sheet(images, columns, cell), *out);
    return 0;
}

}  // namespace sinew::viewer
