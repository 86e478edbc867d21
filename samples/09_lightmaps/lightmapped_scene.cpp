#include "lightmapped_scene.hpp"

#include "../common/framing.hpp"

#include <sinew/animation/error.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/lightmap/output.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdio>

namespace sinew::samples {

namespace {

engine::Image checker(int size, int cells) {
    engine::Image image(size, size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool dark = ((x * cells / size) + (y * cells / size)) % 2 == 0;
            auto* p = image.pixel(x, y);
            p[0] = dark ? 190 : 235;
            p[1] = dark ? 196 : 238;
            p[2] = dark ? 184 : 226;
            p[3] = 255;
        }
    return image;
}

engine::Image to_image(int width, int height, std::vector<std::uint8_t> rgba) {
    engine::Image image;
    image.width = width;
    image.height = height;
    image.rgba = std::move(rgba);
    return image;
}

// The atlas must not be mipmapped (levels would mix neighbouring charts) and clamps at its edge.
const engine::TextureDesc atlas_texture{GL_CLAMP_TO_EDGE, GL_LINEAR, GL_LINEAR, false};

struct LightmappedVertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
    glm::vec2 lightmap_uv;
};

constexpr GLuint lightmap_uv_location = 6;

// The time it takes the character to walk its line once, and the line.
constexpr float walk_speed = 1.1f, walk_from = 3.0f, walk_to = -6.0f;

}  // namespace

LightmappedScene::LightmappedScene(engine::Context& context, const engine::ShaderLibrary& shaders,
                                   const LightmapSceneOptions& options)
    : options_(options), scene_(lightmap::demo_scene()) {
    if (options.cascades < 0 || options.cascades > shadows::max_cascades)
        throw Error("--cascades: " + std::to_string(options.cascades) + " is outside 0.." + std::to_string(shadows::max_cascades));
    if (options.cascades == 0 && options.show == LightmapSceneOptions::Show::realtime_shadow)
        throw Error("--show realtime-shadow needs real-time shadows (--cascades 1 or more)");

    // The bake, or the cache when it was made from this scene with these settings.
    const lightmap::BakeSettings settings = [] {
        lightmap::BakeSettings s = lightmap::demo_bake_settings();
        if (isatty(2) == 1)
            s.progress = [last = -1](float done) mutable {
                const int percent = int(done * 100.0f);
                if (percent == last) return;
                last = percent;
                std::fprintf(stderr, "\rbake: %3d%%%s", percent, percent == 100 ? "\n" : "");
            };
        return s;
    }();
    const std::uint64_t hash = lightmap::bake_hash(scene_, settings);
    const auto exr = options.cache / "lightmap.exr";
    if (!options.rebake) {
        map_.atlas = lightmap::build_atlas(scene_, settings.atlas);
        baked_ = !lightmap::read_cached_lightmap(map_, exr, hash);
    } else {
        baked_ = true;
    }
    if (baked_) {
        map_ = lightmap::bake(scene_, settings);
        lightmap::write_lightmap(map_, options.cache, "lightmap", hash);
    }

    // Each mesh unindexed (the atlas gives each triangle corner its own UV), positions in world.
    ground_texture_ = engine::Texture(checker(256, 8), {GL_REPEAT, GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, true});
    light_texture_ = engine::Texture(to_image(map_.width(), map_.height(), lightmap::preview_rgba8(map_)), atlas_texture);
    {
        std::vector<std::uint8_t> visibility(map_.sun_visibility.size() * 4);
        for (std::size_t i = 0; i < map_.sun_visibility.size(); ++i)
            for (int c = 0; c < 4; ++c)
                visibility[4 * i + std::size_t(c)] = std::uint8_t(std::lround(std::clamp(map_.sun_visibility[i], 0.0f, 1.0f) * 255.0f));
        visibility_texture_ = engine::Texture(to_image(map_.width(), map_.height(), std::move(visibility)), atlas_texture);
    }
    const engine::VertexAttribute attributes[] = {
        {engine::attribute::position, 3, GL_FLOAT, offsetof(LightmappedVertex, position)},
        {engine::attribute::normal, 3, GL_FLOAT, offsetof(LightmappedVertex, normal)},
        {engine::attribute::uv, 2, GL_FLOAT, offsetof(LightmappedVertex, uv)},
        {lightmap_uv_location, 2, GL_FLOAT, offsetof(LightmappedVertex, lightmap_uv)},
    };
    for (std::size_t m = 0; m < scene_.meshes.size(); ++m) {
        const lightmap::Mesh& mesh = scene_.meshes[m];
        std::vector<LightmappedVertex> vertices;
        std::vector<std::uint32_t> indices;
        shadows::Aabb box;
        for (std::size_t k = 0; k < mesh.indices.size(); ++k) {
            const std::size_t t = k / 3;
            const glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                            c = mesh.positions[mesh.indices[3 * t + 2]];
            const glm::vec3 p = mesh.positions[mesh.indices[k]];
            // The checker in world XZ, a cell every half unit.
            vertices.push_back({p, glm::normalize(glm::cross(b - a, c - a)), glm::vec2(p.x, p.z) * 0.25f, map_.atlas.corner_uvs[m][k]});
            indices.push_back(std::uint32_t(k));
            box.add(p);
        }
        const bool ground = mesh.name == "ground";
        draws_.push_back({engine::Mesh(std::as_bytes(std::span(vertices)), sizeof(LightmappedVertex), attributes, indices),
                          ground ? glm::vec4(1.0f) : glm::vec4(mesh.albedo, 1.0f), ground, ground, box});
        scene_bounds_.add(box);
    }

    camera_.position = {-4.2f, 3.6f, 6.5f};
    camera_.target = {0.6f, 0.4f, -4.0f};
    camera_.fov_y_degrees = 50.0f;
    camera_.near_plane = 0.2f;
    camera_.far_plane = 60.0f;

    const std::string defines = options.cascades > 0 ? shadows::shadow_defines(0, options.cascades) : std::string();
    program_ = engine::build_program(shaders, context.api(), {"lightmap.vert", "lightmap.frag", defines});
    if (options.character) {
        character_ = demo::make_character();
        walk_ = find_clip(character_, "walk");
        skinned_ = std::make_unique<engine::SkinnedModel>(context, character_);
        palettes_ = engine::make_palettes(character_);
        animator_ = std::make_unique<animation::Animator>(character_);
        // The line it walks, 2 units of height over it.
        scene_bounds_.add(glm::vec3(-3.3f, 0.0f, walk_to - 1.0f));
        scene_bounds_.add(glm::vec3(-1.3f, 2.0f, walk_from + 1.0f));
    }
    if (options.cascades > 0 || options.character) {
        renderer::ShadowSettings shadow_settings;
        shadow_settings.cascades = options.cascades;
        shadow_settings.resolution = options.shadow_size;
        if (const auto problem = shadow_settings.validate(); !problem.empty()) throw Error(problem);
        renderer_ = std::make_unique<renderer::FrameRenderer>(context, shaders, shadow_settings);
        // The boxes cast into the cascades (closed: back faces culled); the flat ground casts on
        // nothing. The renderer shades none of them: the baked pass below does.
        for (const auto& d : draws_) {
            renderer::StaticMesh m;
            m.mesh = &d.mesh;
            m.material.color = d.color;
            m.bounds = d.box;
            m.casts = !d.ground;
            m.closed = !d.ground;
            m.visible = false;
            casters_.push_back(m);
        }
        if (options.cascades > 0) shadow_uniforms_ = shadows::ShadowUniforms(program_);
    }
}

glm::vec3 LightmappedScene::character_position(float seconds) const {
    const float length = walk_from - walk_to;
    return {-2.3f, 0.0f, walk_from - std::fmod(seconds * walk_speed, length)};
}

glm::vec2 LightmappedScene::project(glm::vec3 world, int width, int height) const {
    const glm::vec4 clip = camera_.view_projection(float(width) / float(height)) * glm::vec4(world, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return {(ndc.x * 0.5f + 0.5f) * float(width), (0.5f - ndc.y * 0.5f) * float(height)};
}

void LightmappedScene::draw_static(int pass) const {
    for (const auto& d : draws_) {
        glUniform4fv(program_.uniform("uColor"), 1, glm::value_ptr(d.color));
        glUniform1i(program_.uniform("uUseTexture"), d.textured ? 1 : 0);
        glUniform1i(program_.uniform("uGround"), d.ground ? 1 : 0);
        glUniform1i(program_.uniform("uLightmapPass"), pass);
        d.mesh.draw();
    }
}

void LightmappedScene::draw(float seconds, int width, int height) {
    using Show = LightmapSceneOptions::Show;
    const float aspect = float(width) / float(std::max(1, height));
    const bool shadow_view = options_.show == Show::baked_shadow || options_.show == Show::realtime_shadow;
    const bool with_character = skinned_ && !shadow_view;
    if (with_character) {
        animation::AnimatorInput input;
        input.base = {walk_, seconds, animation::Wrap::loop};
        animator_->update(input);
        engine::compute_palettes(character_, animator_->models(), palettes_);
        // Walking toward -Z: the character faces +Z, so half a turn.
        character_world_ = glm::rotate(glm::translate(glm::mat4(1.0f), character_position(seconds)), glm::pi<float>(), {0, 1, 0});
    }
    const glm::mat4 view = camera_.view(), projection = camera_.projection(aspect);
    if (renderer_) {
        // The renderer's frame: the depth pass of every caster and the character lit with its
        // shadows; the statics are the baked pass's below.
        const renderer::Character character{skinned_.get(), &palettes_, character_world_, true, true, {0.3f, 0.75f, 0.1f, 40.0f}, {}};
        renderer::Frame frame;
        frame.camera = camera_;
        const glm::vec3 sun = glm::normalize(scene_.suns[0].direction);
        frame.light = {glm::vec3(0.0f, 0.0f, -5.0f) - sun * 60.0f, sun};
        frame.width = width;
        frame.height = height;
        if (with_character) frame.characters = {&character, 1};
        frame.meshes = casters_;
        frame.scene_bounds = scene_bounds_;
        renderer::View v = renderer_->view();
        v.clear_color = shadow_view ? glm::vec4(0.0f, 0.0f, 0.0f, 1.0f) : glm::vec4(0.55f, 0.65f, 0.78f, 1.0f);
        renderer_->set_view(v);
        renderer_->render(frame);
    } else {
        glClearColor(shadow_view ? 0.0f : 0.55f, shadow_view ? 0.0f : 0.65f, shadow_view ? 0.0f : 0.78f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    glEnable(GL_DEPTH_TEST);
    // Against the character's depth from the renderer's pass; the boxes are closed and the
    // ground faces up, so back faces are culled.
    glEnable(GL_CULL_FACE);
    glDepthFunc(GL_LEQUAL);

    program_.use();
    glUniformMatrix4fv(program_.uniform("uView"), 1, GL_FALSE, glm::value_ptr(view));
    glUniformMatrix4fv(program_.uniform("uProjection"), 1, GL_FALSE, glm::value_ptr(projection));
    glUniform3fv(program_.uniform("uSunIrradiance"), 1, glm::value_ptr(scene_.suns[0].irradiance));
    const glm::vec3 sun = glm::normalize(scene_.suns[0].direction);
    glUniform3fv(program_.uniform("uSunDirection"), 1, glm::value_ptr(sun));
    glUniform1i(program_.uniform("uBase"), 0);
    glUniform1i(program_.uniform("uLightmap"), 1);
    glUniform1i(program_.uniform("uSunVisibility"), 3);
    if (renderer_ && renderer_->has_shadows()) shadow_uniforms_.apply(renderer_->cascades(), *renderer_->shadow_maps(), 2, sampling_);
    program_.use();
    ground_texture_.bind(0);
    light_texture_.bind(1);
    visibility_texture_.bind(3);

    switch (options_.show) {
        case Show::unlit: draw_static(0); break;
        case Show::baked_shadow: draw_static(3); break;
        case Show::realtime_shadow: draw_static(4); break;
        case Show::lit:
            if (options_.method == LightmapSceneOptions::Method::one_pass) {
                draw_static(2);
            } else {
                // The handbook's two passes: the base, then the map multiplied onto it. The second
                // pass draws the same triangles with the same vertex stage, so GL_LEQUAL passes
                // exactly where the first one wrote.
                draw_static(0);
                glDepthMask(GL_FALSE);
                glEnable(GL_BLEND);
                glBlendFunc(GL_DST_COLOR, GL_ZERO);
                draw_static(1);
                glDisable(GL_BLEND);
                glDepthMask(GL_TRUE);
            }
            break;
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glActiveTexture(GL_TEXTURE0);
}

}  // namespace sinew::samples
