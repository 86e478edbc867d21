#pragma once
// `--show shadowmaps`: the depth layers of a shadow-map array side by side as one image, depth
// as grey (black at the light, white where nothing was drawn), a gap between layers.
#include <sinew/engine/image.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/shadows/shadow_map.hpp>

namespace sinew::shadows {

class ShadowMapView {
public:
    ShadowMapView(const engine::ShaderLibrary& library, engine::Api api);  // builds shadow_debug.*

    // layers() cells of cell_size pixels in a row (count <= 0: all layers). Leaves the map's
    // sampling state (compare mode, filters) as it found it and restores the framebuffer.
    raster::Image render(const ShadowMapArray& maps, int cell_size, int count = 0) const;

private:
    engine::Program program_;
    engine::VertexArrayHandle empty_vao_;
};

}  // namespace sinew::shadows
