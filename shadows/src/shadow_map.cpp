#include <sinew/animation/error.hpp>
#include <sinew/shadows/shadow_map.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace sinew::shadows {

namespace {

void set_depth_texture_parameters(GLenum target) {
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(target, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(target, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
}

std::string hex(GLenum code) {
    char text[16];
    std::snprintf(text, sizeof text, "0x%04X", unsigned(code));
    return text;
}

void check_complete(const char* what, int resolution, int layers) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw Error(std::string("shadows: ") + what + " " + std::to_string(resolution) + "x" + std::to_string(resolution) +
                    "x" + std::to_string(layers) + " framebuffer is incomplete (status " + hex(status) + ")");
}

SavedDepthPassState save_state() {
    SavedDepthPassState s;
    GLint depth_func = 0, cull_mode = 0, front_face = 0;
    GLboolean depth_mask = GL_TRUE;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &s.framebuffer);
    glGetIntegerv(GL_VIEWPORT, s.viewport);
    s.polygon_offset = glIsEnabled(GL_POLYGON_OFFSET_FILL);
    glGetFloatv(GL_POLYGON_OFFSET_FACTOR, &s.offset_factor);
    glGetFloatv(GL_POLYGON_OFFSET_UNITS, &s.offset_units);
    s.depth_test = glIsEnabled(GL_DEPTH_TEST);
    glGetBooleanv(GL_DEPTH_WRITEMASK, &depth_mask);
    glGetIntegerv(GL_DEPTH_FUNC, &depth_func);
    s.scissor_test = glIsEnabled(GL_SCISSOR_TEST);
    glGetIntegerv(GL_SCISSOR_BOX, s.scissor);
    s.cull_face = glIsEnabled(GL_CULL_FACE);
    glGetIntegerv(GL_CULL_FACE_MODE, &cull_mode);
    glGetIntegerv(GL_FRONT_FACE, &front_face);
    s.depth_mask = depth_mask == GL_TRUE;
    s.depth_func = std::uint32_t(depth_func);
    s.cull_mode = std::uint32_t(cull_mode);
    s.front_face = std::uint32_t(front_face);
    // The depth pass covers whole layers (and scissors its own clears); casters cull back faces
    // where they are closed (SkinnedModel::draw_with's cull_closed).
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    return s;
}

void restore_state(const SavedDepthPassState& s) {
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(s.framebuffer));
    glViewport(s.viewport[0], s.viewport[1], s.viewport[2], s.viewport[3]);
    glPolygonOffset(s.offset_factor, s.offset_units);
    if (s.polygon_offset)
        glEnable(GL_POLYGON_OFFSET_FILL);
    else
        glDisable(GL_POLYGON_OFFSET_FILL);
    if (s.depth_test)
        glEnable(GL_DEPTH_TEST);
    else
        glDisable(GL_DEPTH_TEST);
    glDepthMask(s.depth_mask ? GL_TRUE : GL_FALSE);
    glDepthFunc(GLenum(s.depth_func));
    glScissor(s.scissor[0], s.scissor[1], s.scissor[2], s.scissor[3]);
    if (s.scissor_test)
        glEnable(GL_SCISSOR_TEST);
    else
        glDisable(GL_SCISSOR_TEST);
    glCullFace(GLenum(s.cull_mode));
    glFrontFace(GLenum(s.front_face));
    if (s.cull_face)
        glEnable(GL_CULL_FACE);
    else
        glDisable(GL_CULL_FACE);
}

void prepare_depth_target(int resolution, float factor, float units) {
    glViewport(0, 0, resolution, resolution);
    glDepthMask(GL_TRUE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(factor, units);
}

void check_resolution(int resolution, int layers) {
    if (resolution < 16 || resolution > 8192)
        throw Error("shadows: resolution " + std::to_string(resolution) + " is outside 16..8192");
    if (layers < 1 || layers > max_cascades)
        throw Error("shadows: " + std::to_string(layers) + " layers is outside 1.." + std::to_string(max_cascades));
}

bool overlap(const TexelRect& a, const TexelRect& b) {
    return a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1;  // touching counts
}

TexelRect unite(const TexelRect& a, const TexelRect& b) {
    return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

// Adds r to a layer's footprints, merged with those it overlaps so a texel is cleared once.
// Past max_rects separate ones (each a clear call) they collapse into their bounding rect.
void add_footprint(std::vector<TexelRect>& rects, TexelRect r) {
    constexpr std::size_t max_rects = 16;
    for (bool merged = true; merged;) {
        merged = false;
        for (auto it = rects.begin(); it != rects.end(); ++it)
            if (overlap(*it, r)) {
                r = unite(*it, r);
                rects.erase(it);
                merged = true;
                break;
            }
    }
    rects.push_back(r);
    if (rects.size() > max_rects) {
        for (const TexelRect& q : rects) r = unite(r, q);
        rects.assign(1, r);
    }
}

// Clears what `drawn` says the layer holds: all of it when that covers a quarter of the layer
// or more (a full clear is the fast path everywhere; on llvmpipe a scissored one draws a quad,
// about four times the cost a texel), else each rectangle scissored.
void clear_drawn(std::vector<TexelRect>& drawn, int resolution) {
    long long area = 0;
    for (const TexelRect& r : drawn) area += r.area();
    glDepthMask(GL_TRUE);
    if (area * 4 >= (long long)resolution * resolution) {
        glClear(GL_DEPTH_BUFFER_BIT);
    } else if (!drawn.empty()) {
        glEnable(GL_SCISSOR_TEST);
        for (const TexelRect& r : drawn) {
            glScissor(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
            glClear(GL_DEPTH_BUFFER_BIT);
        }
        glDisable(GL_SCISSOR_TEST);
    }
    drawn.clear();
}

}  // namespace

CascadeCamera cascade_camera(const engine::Camera& camera, float aspect) {
    CascadeCamera c;
    c.view = camera.view();
    c.fov_y_degrees = camera.fov_y_degrees;
    c.aspect = aspect;
    c.near_plane = camera.near_plane;
    c.far_plane = camera.far_plane;
    return c;
}

TexelRect cascade_footprint(const Cascade& cascade, int resolution, const Aabb& world_box) {
    if (world_box.empty() || resolution <= 0) return {};
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (const glm::vec3& p : world_box.corners()) {
        const glm::vec2 t(shadow_texel_position(cascade, resolution, p));
        lo = glm::min(lo, t);
        hi = glm::max(hi, t);
    }
    // A texel of slack each side: the rasterizer's coverage of an edge through a texel.
    const float size = float(resolution);
    lo = glm::clamp(glm::floor(lo) - 1.0f, glm::vec2(0.0f), glm::vec2(size));
    hi = glm::clamp(glm::ceil(hi) + 1.0f, glm::vec2(0.0f), glm::vec2(size));
    if (!(lo.x < hi.x && lo.y < hi.y)) return {};
    return {int(lo.x), int(lo.y), int(hi.x), int(hi.y)};
}

bool CascadeLayer::admit(const Aabb& world_box) {
    if (!cascade_touches(cascade_, world_box)) return false;
    const TexelRect r = cascade_footprint(cascade_, resolution_, world_box);
    if (!r.empty()) add_footprint(drawn_, r);
    return true;
}

void CascadeLayer::admit_all() { drawn_.assign(1, TexelRect{0, 0, resolution_, resolution_}); }

float depth_units_for(float world, float depth_range, int depth_bits) {
    // One unit of an n-bit fixed-point depth buffer is 2^-n of the [0, 1] window depth range.
    if (!(depth_range > 0.0f)) return 0.0f;
    return world / depth_range * std::ldexp(1.0f, depth_bits);
}

int cascade_depth_bits_for(int pcf_radius, bool pcss) { return pcss || pcf_radius >= 1 ? 24 : 16; }

ShadowMapArray::ShadowMapArray(int resolution, int layers, int depth_bits) {
    check_resolution(resolution, layers);
    if (depth_bits != 16 && depth_bits != 24)
        throw Error("shadows: cascade depth of " + std::to_string(depth_bits) + " bits is not 16 or 24");
    texture_ = engine::make_texture();
    framebuffer_ = engine::make_framebuffer();
    resolution_ = resolution;
    layers_ = layers;
    depth_bits_ = depth_bits;
    glBindTexture(GL_TEXTURE_2D_ARRAY, texture_.get());
    if (depth_bits == 16)
        glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT16, resolution, resolution, layers, 0, GL_DEPTH_COMPONENT,
                     GL_UNSIGNED_SHORT, nullptr);
    else
        glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT24, resolution, resolution, layers, 0, GL_DEPTH_COMPONENT,
                     GL_UNSIGNED_INT, nullptr);
    // Settings validate() takes can still be more than this GL holds (8 layers of 8192 are
    // 2 GiB); the incomplete framebuffer that follows would not say why. The GL error itself
    // is reported too, by the context's debug output where it has one.
    if (glGetError() == GL_OUT_OF_MEMORY) {
        const double mib = double(resolution) * resolution * layers * (depth_bits == 16 ? 2 : 4) / (1024.0 * 1024.0);
        throw Error("shadows: cascade array " + std::to_string(resolution) + "x" + std::to_string(resolution) + "x" +
                    std::to_string(layers) + " (" + std::to_string(std::lround(mib)) +
                    " MiB) is more than the GL can allocate; lower the resolution or the cascade count");
    }
    set_depth_texture_parameters(GL_TEXTURE_2D_ARRAY);
    glBindTexture(GL_TEXTURE_2D_ARRAY, 0);

    GLint previous = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, texture_.get(), 0, 0);
    const GLenum none = GL_NONE;
    glDrawBuffers(1, &none);
    glReadBuffer(GL_NONE);
    check_complete("cascade array", resolution, layers);
    // Every layer starts cleared (far), so an unused layer reads as lit.
    for (int i = 0; i < layers; ++i) {
        glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, texture_.get(), 0, i);
        glClear(GL_DEPTH_BUFFER_BIT);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));
}

SavedDepthPassState ShadowMapArray::begin() const {
    SavedDepthPassState saved = save_state();
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
    return saved;
}

CascadeLayer ShadowMapArray::begin_cascade(int i, const CascadeSet& set, const DepthBias& bias) {
    const Cascade& c = set.cascades[std::size_t(i)];
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, texture_.get(), 0, i);
    auto& drawn = drawn_[std::size_t(i)];
    if (!footprint_clears_) drawn.assign(1, TexelRect{0, 0, resolution_, resolution_});
    clear_drawn(drawn, resolution_);
    const float range = c.box_max.z - c.box_min.z;
    prepare_depth_target(resolution_, bias.slope, depth_units_for(bias.constant_texels * c.texel_world_size, range, depth_bits_));
    return CascadeLayer(i, c, resolution_, drawn);
}

void delete_sampler(std::uint32_t name) { glDeleteSamplers(1, &name); }

std::uint32_t ShadowMapArray::depth_sampler() const {
    if (!depth_sampler_) {
        GLuint name = 0;
        glGenSamplers(1, &name);
        glSamplerParameteri(name, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glSamplerParameteri(name, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glSamplerParameteri(name, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glSamplerParameteri(name, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glSamplerParameteri(name, GL_TEXTURE_COMPARE_MODE, GL_NONE);
        depth_sampler_ = engine::GlHandle<delete_sampler>(name);
    }
    return depth_sampler_.get();
}

void ShadowMapArray::invalidate() {
    for (auto& drawn : drawn_) drawn.assign(1, TexelRect{0, 0, resolution_, resolution_});
}

void ShadowMapArray::end(const SavedDepthPassState& saved) const { restore_state(saved); }

LightMatrices directional_light(glm::vec3 direction, const Aabb& bounds, int resolution) {
    check_resolution(resolution, 1);
    const Aabb scene_bounds = usable_bounds(bounds);
    LightMatrices m;
    const glm::mat4 rotation = light_rotation(direction);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : scene_bounds.corners()) {
        const glm::vec3 l = glm::vec3(rotation * glm::vec4(p, 1.0f));
        lo = glm::min(lo, l);
        hi = glm::max(hi, l);
    }
    if (scene_bounds.empty()) lo = hi = glm::vec3(0.0f);
    const float half = std::max({(hi.x - lo.x) * 0.5f, (hi.y - lo.y) * 0.5f, 1e-3f}) * float(resolution) /
                       float(resolution - 2);
    const float texel = 2.0f * half / float(resolution);
    const glm::vec2 centre = glm::round((glm::vec2(lo) + glm::vec2(hi)) * 0.5f / texel) * texel;
    const float pad = std::max(texel, (hi.z - lo.z) * 1e-4f);
    const float top = hi.z + pad, depth = hi.z - lo.z + 2.0f * pad;
    m.view = glm::translate(glm::mat4(1.0f), -glm::vec3(centre, top)) * rotation;
    m.projection = glm::ortho(-half, half, -half, half, 0.0f, depth);
    m.view_proj = m.projection * m.view;
    m.depth_range = depth;
    m.texel_world_size = texel;
    m.direction = unit_light_direction(direction);
    return m;
}

LightMatrices spot_light(glm::vec3 position, glm::vec3 direction, float cone_degrees, float near_plane,
                         float far_plane, int resolution) {
    LightMatrices m;
    const glm::vec3 d = unit_light_direction(direction);
    const glm::vec3 up = std::abs(d.y) > 0.99f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
    m.view = glm::lookAt(position, position + d, up);
    m.projection = glm::perspective(glm::radians(cone_degrees), 1.0f, near_plane, far_plane);
    m.view_proj = m.projection * m.view;
    m.depth_range = far_plane - near_plane;
    m.texel_per_distance = 2.0f * std::tan(glm::radians(cone_degrees) * 0.5f) / float(resolution);
    m.texel_world_size = m.texel_per_distance * far_plane;
    m.position = position;
    m.direction = d;
    m.perspective = true;
    return m;
}

ShadowMap::ShadowMap(int resolution) {
    check_resolution(resolution, 1);
    texture_ = engine::make_texture();
    framebuffer_ = engine::make_framebuffer();
    resolution_ = resolution;
    glBindTexture(GL_TEXTURE_2D, texture_.get());
    static_assert(single_map_depth_bits == 24);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, resolution, resolution, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT,
                 nullptr);
    set_depth_texture_parameters(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, 0);
    GLint previous = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, texture_.get(), 0);
    const GLenum none = GL_NONE;
    glDrawBuffers(1, &none);
    glReadBuffer(GL_NONE);
    check_complete("single map", resolution, 1);
    glClear(GL_DEPTH_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));
}

SavedDepthPassState ShadowMap::begin(const LightMatrices& light, const DepthBias& bias) const {
    // An empty map's framebuffer is 0: the game's own, whose depth the clear below would wipe.
    if (!*this) throw Error("shadows: the shadow map is empty (default-made or moved from)");
    SavedDepthPassState saved = save_state();
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
    // A perspective depth buffer is not linear: the constant part is a plain unit count there.
    const float units = light.perspective ? bias.constant_texels * 4.0f
                                          : depth_units_for(bias.constant_texels * light.texel_world_size, light.depth_range,
                                                            single_map_depth_bits);
    glDepthMask(GL_TRUE);
    glClear(GL_DEPTH_BUFFER_BIT);
    prepare_depth_target(resolution_, bias.slope, units);
    return saved;
}

void ShadowMap::end(const SavedDepthPassState& saved) const { restore_state(saved); }

DepthPrograms build_depth_programs(const engine::ShaderLibrary& library, engine::Api api) {
    DepthPrograms p;
    p.static_mesh = engine::build_program(library, api, {"shadow_depth.vert", "shadow_depth.frag"});
    p.skinned_mesh = engine::build_program(library, api, {"shadow_depth.vert", "shadow_depth.frag", "#define SINEW_SKINNED 1\n"});
    return p;
}

DepthUniforms::DepthUniforms(const engine::Program& program)
    : program_(program.id()), light_view_proj_(program.uniform("uLightViewProj")), model_(program.uniform("uModel")) {}

void DepthUniforms::set(const glm::mat4& light_view_proj, const glm::mat4& model) const {
    glUseProgram(program_);
    glUniformMatrix4fv(light_view_proj_, 1, GL_FALSE, &light_view_proj[0][0]);
    glUniformMatrix4fv(model_, 1, GL_FALSE, &model[0][0]);
}

}  // namespace sinew::shadows
