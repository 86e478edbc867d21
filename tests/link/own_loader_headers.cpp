// Every public header of the GL libraries, included after a game's own GL declarations
// (Khronos' glcorearb.h, as glad or GLEW would provide them): none may pull in a GL loader of
// its own (libepoxy refuses to follow GL/gl.h, and GL/gl.h conflicts with glcorearb.h).
#include <GL/glcorearb.h>

#include <sinew/engine/camera.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/gl.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/engine/mesh.hpp>
#include <sinew/engine/shader.hpp>
#include <sinew/engine/skinned_model.hpp>
#include <sinew/engine/texture.hpp>
#include <sinew/engine/transform.hpp>
#include <sinew/platform/context.hpp>
#include <sinew/renderer/frame_renderer.hpp>
#include <sinew/shadows/shadow_map.hpp>
#include <sinew/shadows/shadow_map_view.hpp>
#include <sinew/shadows/shadow_uniforms.hpp>


// A game passes its own GL names and enums where sinew takes them.
static_assert(sizeof(GLuint) == sizeof(std::uint32_t) && sizeof(GLint) == sizeof(std::int32_t));

int main() {
    const sinew::engine::TextureDesc desc{GL_CLAMP_TO_EDGE, GL_NEAREST, GL_NEAREST, false};
    return desc.wrap == sinew::engine::texture_param::clamp_to_edge ? 0 : 1;
}
