#include <sinew/animation/error.hpp>
#include <sinew/renderer/frame_renderer.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sinew::renderer {

std::string ShadowSettings::validate() const {
    if (cascades < 0 || cascades > shadows::max_cascades)
        return "shadows: " + std::to_string(cascades) + " cascades is outside 0.." + std::to_string(shadows::max_cascades);
    if (cascades == 0) return {};
    if (!(pcss_light_size >= 0.0f) || !std::isfinite(pcss_light_size))
        return "shadows: PCSS light size " + std::to_string(pcss_light_size) + " must be positive and finite (0: off)";
    if (cache_interval < 1)
        return "shadows: cache interval " + std::to_string(cache_interval) + " must be 1 (every frame) or more";
    if (!(cache_margin >= 0.0f && cache_margin <= 1.0f))
        return "shadows: cache margin " + std::to_string(cache_margin) + " is outside 0..1";
    if (pcf_radius < 0 || pcf_radius > shadows::max_pcf_radius)
        return "shadows: PCF radius " + std::to_string(pcf_radius) + " is outside 0.." +
               std::to_string(shadows::max_pcf_radius);
    return cascade_settings().validate();
}

shadows::CascadeSettings ShadowSettings::cascade_settings() const {
    shadows::CascadeSettings s;
    s.count = cascades;
    s.lambda = lambda;
    s.resolution = resolution;
    s.stable = stable;
    s.blend_band = blend_band;
    s.far_margin = cache_interval > 1 ? cache_margin : 0.0f;
    return s;
}

// A lit program (lit.vert or skinned.vert, then lit.frag) and its locations, looked up once.
struct FrameRenderer::Lit {
    std::string skinning_defines;  // SkinnedModel::skinning_defines(); empty: static meshes
    bool shadowed = false;
    engine::Program program;
    std::int32_t model = -1, model_view = -1, view = -1, projection = -1, normal = -1, light = -1, color = -1,
                 emissive = -1, ambient = -1, diffuse = -1, specular = -1, shininess = -1, use_texture = -1,
                 texture = -1, palette = -1;
    shadows::ShadowUniforms shadow;

    void locate() {
        const engine::Program& p = program;
        model = p.uniform("uModel");
        model_view = p.uniform("uModelView");
        view = p.uniform("uView");
        projection = p.uniform("uProjection");
        normal = p.uniform("uNormalMat");
        light = p.uniform("uLightPosViewSpace");
        color = p.uniform("uColor");
        emissive = p.uniform("uEmissive");
        ambient = p.uniform("uAmbient");
        diffuse = p.uniform("uDiffuse");
        specular = p.uniform("uSpecular");
        shininess = p.uniform("uShininess");
        use_texture = p.uniform("uUseTexture");
        texture = p.uniform("uTexture");
        palette = p.uniform("uPalette");
        if (shadowed) shadow = shadows::ShadowUniforms(p);
    }
    void set_phong(const Phong& phong, const glm::vec3& emission) const {
        glUniform1f(ambient, phong.ambient);
        glUniform1f(diffuse, phong.diffuse);
        glUniform1f(specular, phong.specular);
        glUniform1f(shininess, phong.shininess);
        glUniform3fv(emissive, 1, glm::value_ptr(emission));
    }
};

// shadow_depth.vert/.frag, static (no skinning defines) or skinned for a palette size and method.
struct FrameRenderer::Depth {
    std::string skinning_defines;
    engine::Program program;
    std::int32_t light_view_proj = -1;
    engine::SkinningUniforms skinning;  // uModel and, when skinned, uPalette
};

namespace {

constexpr int shadow_unit = 1;  // the material texture is on unit 0

// Front faces counter-clockwise, flipped by a mirroring world matrix.
void cull_back_faces(const glm::mat4& world, bool closed) {
    if (!closed) {
        glDisable(GL_CULL_FACE);
        return;
    }
    glEnable(GL_CULL_FACE);
    glCullFace(glm::determinant(glm::mat3(world)) < 0.0f ? GL_FRONT : GL_BACK);
}

animation::Aabb world_box(const animation::Aabb& box, const glm::mat4& world) {
    animation::Aabb out;
    if (box.empty()) return out;
    for (const glm::vec3& p : box.corners()) out.add(glm::vec3(world * glm::vec4(p, 1.0f)));
    return out;
}

// Texels a lookup reads beside its pixel: the bilinear tap and the kernel (PCSS's blocker
// search and filter reach SINEW_PCSS_MAX_TEXELS), then the normal offset.
float lookup_reach_texels(const ShadowSettings& s) {
    return 2.0f + (s.pcss_light_size > 0.0f ? 8.0f : float(s.pcf_radius)) + s.bias.normal_offset_texels;
}

// Can the shadow of the world box `caster` (the box swept away from the light along `d`,
// without end) touch the world box `receiver` widened by `margin` on every side? Separating
// axes of the two convex solids: the world axes (the faces of both boxes) and each axis
// crossed with d (the swept sides), which is exact for the solids, and so conservative for
// whatever the boxes hold.
bool shadow_reaches(const animation::Aabb& caster, const animation::Aabb& receiver, glm::vec3 d, float margin) {
    const glm::vec3 cc = 0.5f * (caster.min + caster.max), ch = caster.max - cc;
    const glm::vec3 rc = 0.5f * (receiver.min + receiver.max), rh = receiver.max - rc + glm::vec3(margin);
    const glm::vec3 axes[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, glm::cross(glm::vec3(1, 0, 0), d),
                               glm::cross(glm::vec3(0, 1, 0), d), glm::cross(glm::vec3(0, 0, 1), d)};
    for (int i = 0; i < 6; ++i) {
        const glm::vec3& a = axes[i];
        const glm::vec3 abs_a = glm::abs(a);
        const float r = glm::dot(rc, a), r_half = glm::dot(rh, abs_a);
        const float c = glm::dot(cc, a), c_half = glm::dot(ch, abs_a);
        // Along a world axis the sweep runs on without end the way d goes; the crossed axes are
        // perpendicular to d, so the sweep keeps the caster's interval there.
        const float along = i < 3 ? d[i] : 0.0f;
        const float lo = along < 0.0f ? -std::numeric_limits<float>::infinity() : c - c_half;
        const float hi = along > 0.0f ? std::numeric_limits<float>::infinity() : c + c_half;
        if (r + r_half < lo || r - r_half > hi) return false;
    }
    return true;
}

// admit() with a box, or the whole layer for a caster without one.
bool admit(shadows::CascadeLayer& layer, const animation::Aabb& box) {
    if (!box.empty()) return layer.admit(box);
    layer.admit_all();
    return true;
}

}  // namespace

FrameRenderer::FrameRenderer(engine::Context& context, const engine::ShaderLibrary& shaders,
                             const ShadowSettings& shadow_settings, const View& view)
    : context_(&context), shaders_(&shaders), view_(view) {
    configure(shadow_settings);
    line_program_ = engine::build_program(shaders, context.api(), {"line.vert", "color.frag"});
    line_view_projection_ = line_program_.uniform("uViewProjection");
    line_color_ = line_program_.uniform("uColor");
    line_vao_ = engine::make_vertex_array();
    line_buffer_ = engine::make_buffer();
    glBindVertexArray(line_vao_.get());
    glBindBuffer(GL_ARRAY_BUFFER, line_buffer_.get());
    glEnableVertexAttribArray(engine::attribute::position);
    glVertexAttribPointer(engine::attribute::position, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
}

FrameRenderer::~FrameRenderer() = default;

void FrameRenderer::configure(const ShadowSettings& next) {
    if (const auto problem = next.validate(); !problem.empty()) throw Error(problem);
    const bool rebuild = next.cascades != settings_.cascades || next.pcf_radius != settings_.pcf_radius ||
                         (next.pcss_light_size > 0.0f) != (settings_.pcss_light_size > 0.0f);
    if (next.cascades == 0) {
        maps_.reset();
    } else if (const int bits = shadows::cascade_depth_bits_for(next.pcf_radius, next.pcss_light_size > 0.0f);
               !maps_ || next.cascades != maps_->layers() || next.resolution != maps_->resolution() ||
               bits != maps_->depth_bits()) {
        maps_ = std::make_unique<shadows::ShadowMapArray>(next.resolution, next.cascades, bits);
        // Every caster goes through admit() below, so the layers need clearing only where the
        // last frame drew.
        maps_->set_footprint_clears(true);
    }
    settings_ = next;
    if (next.cascades == 0) set_ = {};
    kept_valid_ = {};  // whatever the maps hold was drawn for other settings
    if (rebuild) lit_.clear();
}

void FrameRenderer::set_view(const View& next) {
    if (next.cascade_tint != view_.cascade_tint || next.texel_density != view_.texel_density) lit_.clear();
    view_ = next;
}

std::string FrameRenderer::lit_defines(bool shadowed) const {
    if (!shadowed || settings_.cascades == 0) return {};
    return shadows::shadow_defines(settings_.pcf_radius, settings_.cascades) +
           (settings_.pcss_light_size > 0.0f ? "#define SINEW_SHADOW_PCSS 1\n" : "") +
           (view_.cascade_tint ? "#define SINEW_SHOW_CASCADES 1\n" : "") +
           (view_.texel_density ? "#define SINEW_SHOW_TEXEL_DENSITY 1\n" : "");
}

FrameRenderer::Lit& FrameRenderer::lit_program(const std::string& skinning, bool shadowed) {
    shadowed = shadowed && maps_ != nullptr;
    for (auto& lit : lit_)
        if (lit->skinning_defines == skinning && lit->shadowed == shadowed) return *lit;
    auto lit = std::make_unique<Lit>();
    lit->skinning_defines = skinning;
    lit->shadowed = shadowed;
    lit->program = engine::build_program(*shaders_, context_->api(),
                                         {skinning.empty() ? "lit.vert" : "skinned.vert", "lit.frag",
                                          skinning + lit_defines(shadowed)});
    lit->locate();
    ++programs_built_;
    lit_.push_back(std::move(lit));
    return *lit_.back();
}

FrameRenderer::Depth& FrameRenderer::depth_program(const std::string& skinning) {
    for (auto& depth : depth_)
        if (depth->skinning_defines == skinning) return *depth;
    auto depth = std::make_unique<Depth>();
    depth->skinning_defines = skinning;
    depth->program = engine::build_program(
        *shaders_, context_->api(),
        {"shadow_depth.vert", "shadow_depth.frag", skinning.empty() ? skinning : skinning + "#define SINEW_SKINNED 1\n"});
    depth->light_view_proj = depth->program.uniform("uLightViewProj");
    depth->skinning = engine::SkinningUniforms(depth->program);
    ++programs_built_;
    depth_.push_back(std::move(depth));
    return *depth_.back();
}

void FrameRenderer::render(const Frame& frame) {
    // The draw list is checked whole before anything is drawn.
    for (std::size_t c = 0; c < frame.characters.size(); ++c) {
        const Character& character = frame.characters[c];
        if (!character.model || !character.palettes)
            throw Error("renderer: character " + std::to_string(c) + " has no " + (character.model ? "palettes" : "model"));
        character.model->check(*character.palettes);
    }
    for (std::size_t m = 0; m < frame.meshes.size(); ++m)
        if (!frame.meshes[m].mesh) throw Error("renderer: static mesh " + std::to_string(m) + " has no mesh");
    const float aspect = float(std::max(1, frame.width)) / float(std::max(1, frame.height));
    // This frame's character boxes, from the palettes (animation::skinned_bounds for their method).
    character_boxes_.resize(frame.characters.size());
    for (std::size_t c = 0; c < frame.characters.size(); ++c) {
        const Character& character = frame.characters[c];
        animation::Aabb box;
        const auto parts = character.model->parts();
        for (std::size_t i = 0; i < parts.size(); ++i)
            box.add(animation::skinned_bounds(parts[i].slot_bounds, character.palettes->meshes[i],
                                              character.palettes->method));
        character_boxes_[c] = world_box(box, character.world);
    }
    if (maps_) {
        animation::Aabb bounds = frame.scene_bounds;
        if (bounds.empty()) {
            for (const auto& box : character_boxes_) bounds.add(box);
            for (const auto& mesh : frame.meshes) bounds.add(mesh.bounds);
        }
        const shadows::CascadeCamera camera = shadows::cascade_camera(frame.camera, aspect);
        set_ = shadows::compute_cascades(settings_.cascade_settings(), camera, frame.light.direction, bounds);
        depth_pass(frame, choose_layers(frame));
        // What receiver culling needs (after choose_layers: kept cascades keep their texels).
        caster_boxes_.clear();
        unbounded_caster_ = false;
        for (const StaticMesh& m : frame.meshes) {
            if (!m.casts) continue;
            if (m.bounds.empty()) unbounded_caster_ = true;
            else caster_boxes_.push_back(m.bounds);
        }
        for (std::size_t c = 0; c < frame.characters.size(); ++c) {
            if (!frame.characters[c].casts) continue;
            if (character_boxes_[c].empty()) unbounded_caster_ = true;
            else caster_boxes_.push_back(character_boxes_[c]);
        }
        float texel = 0.0f;
        for (const shadows::Cascade& c : set_.active()) texel = std::max(texel, c.texel_world_size);
        lookup_reach_ = lookup_reach_texels(settings_) * texel;
    }
    lit_pass(frame);
}

bool FrameRenderer::may_be_shadowed(const animation::Aabb& receiver) const {
    if (unbounded_caster_ || receiver.empty() || view_.cascade_tint || view_.texel_density) return true;
    for (const animation::Aabb& caster : caster_boxes_)
        if (shadow_reaches(caster, receiver, set_.light_direction, lookup_reach_)) return true;
    return false;
}

namespace {

// Does the kept cascade's light box still hold the sphere of this frame's slice, with
// margin_texels around it for what a lookup reads beside its pixel (kernel, normal offset)?
bool holds(const shadows::Cascade& kept, const shadows::Cascade& now, float margin_texels) {
    const glm::vec3 p = glm::vec3(kept.light_view * glm::vec4(now.sphere_center, 1.0f));
    const float r = now.sphere_radius + margin_texels * kept.texel_world_size;
    return p.x - r >= kept.box_min.x && p.x + r <= kept.box_max.x && p.y - r >= kept.box_min.y &&
           p.y + r <= kept.box_max.y && p.z - now.sphere_radius >= kept.box_min.z && p.z + now.sphere_radius <= kept.box_max.z;
}

// The cascade with its receivers' rectangle widened by `by` (light-view units, within the box):
// where the receivers can be while the camera moves the slice by up to that much, so a kept map
// holds every caster they need.
shadows::Cascade widened(shadows::Cascade c, float by) {
    if (c.receiver_min.x > c.receiver_max.x) return c;  // nothing receives
    c.receiver_min = glm::max(c.receiver_min - by, glm::vec2(c.box_min));
    c.receiver_max = glm::min(c.receiver_max + by, glm::vec2(c.box_max));
    return c;
}

// Do this frame's receivers (its own light view) lie inside the kept cascade's (widened) ones?
// The two light views differ by a translation alone.
bool receivers_inside(const shadows::Cascade& kept, const shadows::Cascade& now) {
    if (now.receiver_min.x > now.receiver_max.x) return true;  // nothing receives now
    if (kept.receiver_min.x > kept.receiver_max.x) return false;
    const glm::vec2 shift(glm::vec3(kept.light_view * glm::inverse(now.light_view)[3]));
    return glm::all(glm::greaterThanEqual(now.receiver_min + shift, kept.receiver_min)) &&
           glm::all(glm::lessThanEqual(now.receiver_max + shift, kept.receiver_max));
}

}  // namespace

// Which layers to draw this frame: all without caching; with it the near cascade, and each far
// one whose kept map is too old, no longer holds its slice, was drawn under another light, or
// has a caster that moved. The kept ones replace this frame's fit in set_ (the lit pass reads
// them with the matrices they were drawn with).
unsigned FrameRenderer::choose_layers(const Frame& frame) {
    const unsigned all = (1u << set_.count) - 1u;
    if (settings_.cache_interval <= 1) {
        for (int i = 0; i < set_.count; ++i) stats_[std::size_t(i)].age = 0;
        return all;
    }
    const bool same_light = set_.light_space == kept_light_space_;
    const float reach = lookup_reach_texels(settings_);
    kept_light_space_ = set_.light_space;
    unsigned layers = 1u;  // the near cascade, always
    for (int i = 1; i < set_.count; ++i) {
        shadows::Cascade& now = set_.cascades[std::size_t(i)];
        const shadows::Cascade tight = now;
        now = widened(now, settings_.cache_margin * now.sphere_radius);
        // The boxes of the casters in the kept map (or in this frame's fit, when drawing anew).
        const shadows::Cascade& region = kept_valid_[std::size_t(i)] ? kept_[std::size_t(i)] : now;
        casters_now_.clear();
        for (const StaticMesh& m : frame.meshes)
            if (m.casts && (m.bounds.empty() || shadows::cascade_touches(region, m.bounds))) casters_now_.push_back(m.bounds);
        for (std::size_t c = 0; c < frame.characters.size(); ++c)
            if (frame.characters[c].casts && shadows::cascade_touches(region, character_boxes_[c]))
                casters_now_.push_back(character_boxes_[c]);
        CascadeStats& stats = stats_[std::size_t(i)];
        const auto& kept_casters = kept_casters_[std::size_t(i)];
        const bool keep = kept_valid_[std::size_t(i)] && same_light && stats.age + 1 < settings_.cache_interval &&
                          holds(kept_[std::size_t(i)], now, reach) &&
                          receivers_inside(kept_[std::size_t(i)], tight) && casters_now_.size() == kept_casters.size() &&
                          std::equal(casters_now_.begin(), casters_now_.end(), kept_casters.begin(),
                                     [](const animation::Aabb& a, const animation::Aabb& b) {
                                         return a.empty() == b.empty() && (a.empty() || (a.min == b.min && a.max == b.max));
                                     });
        if (keep) {
            // This frame's range and slice, the kept map's projection.
            const shadows::Cascade& k = kept_[std::size_t(i)];
            now.light_view = k.light_view;
            now.light_projection = k.light_projection;
            now.light_view_proj = k.light_view_proj;
            now.box_min = k.box_min;
            now.box_max = k.box_max;
            now.receiver_min = k.receiver_min;
            now.receiver_max = k.receiver_max;
            now.texel_world_size = k.texel_world_size;
            ++stats.age;
            continue;
        }
        layers |= 1u << i;
        if (kept_valid_[std::size_t(i)] && &region != &now) {
            // The casters again, in this frame's fit (what the new map will hold).
            casters_now_.clear();
            for (const StaticMesh& m : frame.meshes)
                if (m.casts && (m.bounds.empty() || shadows::cascade_touches(now, m.bounds))) casters_now_.push_back(m.bounds);
            for (std::size_t c = 0; c < frame.characters.size(); ++c)
                if (frame.characters[c].casts && shadows::cascade_touches(now, character_boxes_[c]))
                    casters_now_.push_back(character_boxes_[c]);
        }
        kept_[std::size_t(i)] = now;
        kept_valid_[std::size_t(i)] = true;
        kept_casters_[std::size_t(i)].assign(casters_now_.begin(), casters_now_.end());
        stats.age = 0;
    }
    stats_[0].age = 0;
    return layers & all;
}

void FrameRenderer::depth_pass(const Frame& frame, unsigned layers) {
    Depth& static_depth = depth_program({});
    for (const Character& c : frame.characters) depth_program(c.model->skinning_defines());
    for (int i = 0; i < set_.count; ++i) {
        CascadeStats& stats = stats_[std::size_t(i)];
        if (!(layers & (1u << i))) stats = {0, 0, false, stats.age};
    }
    maps_->render(set_, settings_.bias, [&](shadows::CascadeLayer& layer) {
        const glm::mat4& light_view_proj = layer.cascade().light_view_proj;
        CascadeStats& stats = stats_[std::size_t(layer.index())];
        stats = {0, 0, true, stats.age};
        static_depth.program.use();
        glUniformMatrix4fv(static_depth.light_view_proj, 1, GL_FALSE, glm::value_ptr(light_view_proj));
        for (const StaticMesh& m : frame.meshes) {
            if (!m.casts || !admit(layer, m.bounds)) continue;
            cull_back_faces(m.world, m.closed);
            glUniformMatrix4fv(static_depth.skinning.model, 1, GL_FALSE, glm::value_ptr(m.world));
            m.mesh->draw();
            ++stats.draws;
            stats.triangles += std::size_t(m.mesh->index_count() / 3);
        }
        for (std::size_t c = 0; c < frame.characters.size(); ++c) {
            const Character& character = frame.characters[c];
            if (!character.casts || !admit(layer, character_boxes_[c])) continue;
            Depth& depth = depth_program(character.model->skinning_defines());
            depth.program.use();
            glUniformMatrix4fv(depth.light_view_proj, 1, GL_FALSE, glm::value_ptr(light_view_proj));
            stats.draws += character.model->draw_with(depth.skinning, *character.palettes, character.world, true);
            for (const auto& part : character.model->parts()) stats.triangles += std::size_t(part.mesh.index_count() / 3);
        }
    }, layers);
}

void FrameRenderer::lit_pass(const Frame& frame) {
    const float aspect = float(std::max(1, frame.width)) / float(std::max(1, frame.height));
    const glm::mat4 view = frame.camera.view(), projection = frame.camera.projection(aspect);
    const glm::vec3 light_view = glm::vec3(view * glm::vec4(frame.light.position, 1.0f));
    const shadows::ShadowSampling sampling{settings_.bias.normal_offset_texels, settings_.pcss_light_size};
    glClearColor(view_.clear_color.r, view_.clear_color.g, view_.clear_color.b, view_.clear_color.a);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_BLEND);
    // Static meshes the game calls closed cull their back faces, which no camera outside them
    // sees. Characters draw both sides: a part closed in its bind pose folds at bent joints,
    // where a back face may be the nearest (culling them changed 112 pixels of huesitos.fbx),
    // and imported meshes are not always closed or consistently wound.
    glDisable(GL_CULL_FACE);
    const bool wireframe = view_.wireframe && !context_->is_gles();

    // Nearest first, as a game would sort: the characters, then the static meshes in the order
    // given, so early depth rejection spares the ground the pixels in front of it.
    unshadowed_receivers_ = 0;
    // Shadowed when it receives and a caster may reach it; counted when only the second fails.
    const auto shadowed = [&](bool receives, const animation::Aabb& box) {
        if (!receives || !maps_) return false;
        if (may_be_shadowed(box)) return true;
        ++unshadowed_receivers_;
        return false;
    };
    for (std::size_t c = 0; c < frame.characters.size(); ++c) {
        const Character& character = frame.characters[c];
        Lit& lit = lit_program(character.model->skinning_defines(), shadowed(character.receives, character_boxes_[c]));
        lit.program.use();
        if (lit.shadowed) lit.shadow.apply(set_, *maps_, shadow_unit, sampling);
        glUniformMatrix4fv(lit.model, 1, GL_FALSE, glm::value_ptr(character.world));
        glUniformMatrix4fv(lit.view, 1, GL_FALSE, glm::value_ptr(view));
        glUniformMatrix4fv(lit.projection, 1, GL_FALSE, glm::value_ptr(projection));
        glUniform3fv(lit.light, 1, glm::value_ptr(light_view));
        lit.set_phong(character.phong, glm::vec3(0.0f));
        glUniform1i(lit.texture, 0);
        if (wireframe) glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        const auto parts = character.model->parts();
        for (std::size_t i = 0; i < parts.size(); ++i) {
            const auto& part = parts[i];
            glUniform4fv(lit.color, 1, glm::value_ptr(part.base_color));
            glUniform1i(lit.use_texture, part.texture ? 1 : 0);
            if (part.texture) part.texture->bind(0);
            engine::upload_palette(lit.palette, character.palettes->meshes[i]);
            part.mesh.draw();
        }
        if (wireframe) glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    }

    const Lit* current = nullptr;
    for (const StaticMesh& m : frame.meshes) {
        if (!m.visible) continue;
        Lit& lit = lit_program({}, shadowed(m.receives, m.bounds));
        if (&lit != current) {
            current = &lit;
            lit.program.use();
            if (lit.shadowed) lit.shadow.apply(set_, *maps_, shadow_unit, sampling);
            glUniformMatrix4fv(lit.projection, 1, GL_FALSE, glm::value_ptr(projection));
            glUniform3fv(lit.light, 1, glm::value_ptr(light_view));
            glUniform1i(lit.texture, 0);
        }
        const glm::mat4 model_view = view * m.world;
        const glm::mat4 normal = glm::transpose(glm::inverse(model_view));
        glUniformMatrix4fv(lit.model, 1, GL_FALSE, glm::value_ptr(m.world));
        glUniformMatrix4fv(lit.model_view, 1, GL_FALSE, glm::value_ptr(model_view));
        glUniformMatrix4fv(lit.normal, 1, GL_FALSE, glm::value_ptr(normal));
        glUniform4fv(lit.color, 1, glm::value_ptr(m.material.color));
        lit.set_phong(m.material.phong, m.material.emissive);
        glUniform1i(lit.use_texture, m.material.texture ? 1 : 0);
        if (m.material.texture) m.material.texture->bind(0);
        cull_back_faces(m.world, m.closed);
        m.mesh->draw();
    }
    glDisable(GL_CULL_FACE);

    if (view_.skeleton) draw_skeletons(frame, projection * view);
}

void FrameRenderer::draw_skeletons(const Frame& frame, const glm::mat4& view_projection) {
    line_points_.clear();
    for (const Character& character : frame.characters) {
        const auto& skeleton = character.model->model().skeleton;
        if (character.joint_models.size() < skeleton.size()) continue;
        for (std::size_t j = 0; j < skeleton.size(); ++j) {
            const auto parent = skeleton.parent(j);
            if (parent < 0) continue;
            line_points_.push_back(glm::vec3(character.world * character.joint_models[std::size_t(parent)][3]));
            line_points_.push_back(glm::vec3(character.world * character.joint_models[j][3]));
        }
    }
    if (line_points_.empty()) return;
    glBindBuffer(GL_ARRAY_BUFFER, line_buffer_.get());
    const auto bytes = GLsizeiptr(line_points_.size() * sizeof(glm::vec3));
    if (line_points_.size() > line_capacity_) {
        line_capacity_ = line_points_.capacity();
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(line_capacity_ * sizeof(glm::vec3)), nullptr, GL_STREAM_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, line_points_.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    line_program_.use();
    const glm::vec4 color{1.0f, 0.9f, 0.2f, 1.0f};
    glUniformMatrix4fv(line_view_projection_, 1, GL_FALSE, glm::value_ptr(view_projection));
    glUniform4fv(line_color_, 1, glm::value_ptr(color));
    // Over the frame, whatever is in front.
    glDisable(GL_DEPTH_TEST);
    glBindVertexArray(line_vao_.get());
    glDrawArrays(GL_LINES, 0, GLsizei(line_points_.size()));
    glBindVertexArray(0);
    glEnable(GL_DEPTH_TEST);
}

raster::Image FrameRenderer::shadow_maps_image(int cell_size) const {
    if (!maps_) throw Error("shadow maps: the renderer has no shadows (cascades 0)");
    if (!map_view_) map_view_ = std::make_unique<shadows::ShadowMapView>(*shaders_, context_->api());
    return map_view_->render(*maps_, cell_size, set_.count);
}

}  // namespace sinew::renderer
