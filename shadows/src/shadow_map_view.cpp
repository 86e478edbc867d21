#include <sinew/animation/error.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/shadows/shadow_map_view.hpp>

#include <epoxy/gl.h>

#include <algorithm>

namespace sinew::shadows {

ShadowMapView::ShadowMapView(const engine::ShaderLibrary& library, engine::Api api)
    : program_(engine::build_program(library, api, {"shadow_debug.vert", "shadow_debug.frag"})),
      empty_vao_(engine::make_vertex_array()) {}

raster::Image ShadowMapView::render(const ShadowMapArray& maps, int cell_size, int count) const {
    if (maps.layers() < 1) throw Error("shadows: the map view has no cascade array to show");
    const int layers = count <= 0 ? maps.layers() : std::min(count, maps.layers());
    const int gap = 4;
    raster::Image out(layers * cell_size + (layers - 1) * gap, cell_size);
    for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
        out.rgba[i] = 40, out.rgba[i + 1] = 40, out.rgba[i + 2] = 48, out.rgba[i + 3] = 255;
    }
    GLint previous_framebuffer = 0, viewport[4] = {};
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous_framebuffer);
    glGetIntegerv(GL_VIEWPORT, viewport);
    const GLboolean depth_test = glIsEnabled(GL_DEPTH_TEST);
    // Made (and its size refused) before anything is changed: the array's compare mode is put
    // back only at the end.
    engine::RenderTarget target(cell_size, cell_size);

    // Plain depth reads need compare mode off, and GLES 3.0 needs NEAREST for them.
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D_ARRAY, maps.texture());
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_NONE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

    target.bind();
    glDisable(GL_DEPTH_TEST);
    program_.use();
    glUniform1i(program_.uniform("uDepthLayers"), 0);
    glUniform1f(program_.uniform("uDepthLow"), 0.0f);
    glUniform1f(program_.uniform("uDepthHigh"), 1.0f);
    glBindVertexArray(empty_vao_.get());
    for (int layer = 0; layer < layers; ++layer) {
        glUniform1f(program_.uniform("uLayer"), float(layer));
        glDrawArrays(GL_TRIANGLES, 0, 3);
        const raster::Image cell = target.read();
        const int x0 = layer * (cell_size + gap);
        for (int y = 0; y < cell_size; ++y)
            std::copy_n(cell.pixel(0, y), std::size_t(cell_size) * 4, out.pixel(x0, y));
    }
    glBindVertexArray(0);

    glBindTexture(GL_TEXTURE_2D_ARRAY, maps.texture());
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous_framebuffer));
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    if (depth_test) glEnable(GL_DEPTH_TEST);
    return out;
}

}  // namespace sinew::shadows
