#pragma once
// What the cascades are, for people and programs: text, JSON and a top-down diagram. GL-free.
#include <sinew/raster/image.hpp>
#include <sinew/shadows/cascades.hpp>

#include <string>

namespace sinew::shadows {

// {"splits": [...], "cascades": [{"near": n, "far": f, "texel_world_size": t,
//   "light_view_proj": [16 numbers, column-major]}, ...]} on one line, numbers with %.9g.
std::string cascades_json(const CascadeSet& set);

// Splits, then per cascade its range, texel size, sphere and light view-proj (rows).
std::string cascades_text(const CascadeSet& set);

// Top-down (world XZ, -Z up the image, +X right): the camera frustum in white, each split plane
// and each cascade's light box (its 12 edges projected onto XZ) in the cascade's colour.
raster::Image cascade_diagram(const CascadeSet& set, const CascadeCamera& camera, int width, int height);

}  // namespace sinew::shadows
