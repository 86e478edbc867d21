#include "scene.hpp"

#include "model_file.hpp"

#include <sinew/animation/bounds.hpp>
#include <sinew/animation/demo_character.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/import/load.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>


namespace sinew::viewer {

SceneOptions parse_scene_options(cli::Args& args) {
    SceneOptions o;
    const bool demo = args.flag("--demo");
    o.clip = args.value_or("--clip", "");
    o.camera = samples::parse_camera(args);
    o.skeleton = args.flag("--skeleton");
    if (auto v = args.value("--cascades")) o.cascades = cli::parse_int("--cascades", *v, 0, shadows::max_cascades);
    if (auto v = args.value("--lambda")) {
        o.lambda = float(cli::parse_double("--lambda", *v));
        if (o.lambda < 0.0f || o.lambda > 1.0f) throw Error("--lambda: '" + *v + "' is outside 0..1");
    }
    if (auto v = args.value("--shadow-size")) o.shadow_size = cli::parse_int("--shadow-size", *v, 16, 8192);
    if (auto v = args.value("--pcf")) o.pcf_radius = cli::parse_int("--pcf", *v, 0, shadows::max_pcf_radius);
    o.stable = !args.flag("--unstable");
    o.casters = args.flag("--casters");
    if (auto v = args.value("--show")) {
        if (*v == "lit") o.show = SceneOptions::Show::lit;
        else if (*v == "cascades") o.show = SceneOptions::Show::cascades;
        else if (*v == "shadowmaps") o.show = SceneOptions::Show::shadowmaps;
        else throw Error("--show: '" + *v + "' is not lit, cascades or shadowmaps");
        if (o.show != SceneOptions::Show::lit && o.cascades == 0) o.cascades = 4;
    }
    if (!demo) {
        auto model = args.positional();
        if (!model) throw Error("needs a MODEL file or --demo");
        o.model = *model;
    }
    return o;
}

namespace {

animation::Model load_model(const SceneOptions& options) {
    if (options.model.empty()) return animation::make_demo_character();
    import::Options import_options;
    import_options.max_palette_joints = std::size_t(std::max(1, engine::palette_capacity()));
    return viewer::load_model_file(options.model, import_options);
}

// The lit programs' defines: the shadow lookup with its kernel and cascade count (0: no
// shadows), and the cascade tint.
std::string lit_defines(int cascades, int pcf_radius, bool tint) {
    if (cascades == 0) return {};
    return shadows::shadow_defines(pcf_radius, cascades) + (tint ? "#define SINEW_SHOW_CASCADES 1\n" : "");
}

engine::Image checker(int size, int cells) {
    engine::Image image(size, size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool dark = ((x * cells / size) + (y * cells / size)) % 2 == 0;
            auto* p = image.pixel(x, y);
            p[0] = dark ? 120 : 165;
            p[1] = dark ? 128 : 170;
            p[2] = dark ? 118 : 158;
            p[3] = 255;
        }
    return image;
}

}  // namespace

Scene::Scene(engine::Context& context, const engine::ShaderLibrary& shaders, const SceneOptions& options)
    : model_(load_model(options)),
      clip_(find_clip(model_, options.clip)),
      bounds_(samples::animated_bounds(model_, clip_)),
      camera_(samples::frame_camera(bounds_, options.camera, 1.25f)),
      animator_(model_),
      skinned_(context, shaders, model_, lit_defines(options.cascades, options.pcf_radius, options.show == SceneOptions::Show::cascades)),
      palettes_(engine::make_palettes(model_)),
      ground_program_(engine::build_program(shaders, context.api(),
                                            {"lit.vert", "lit.frag", lit_defines(options.cascades, options.pcf_radius, options.show == SceneOptions::Show::cascades)})),
      box_(engine::upload(engine::make_cube())),
      ground_texture_(checker(256, 8), {GL_REPEAT, GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, true}),
      pcf_radius_(options.pcf_radius),
      shaders_(&shaders),
      api_(context.api()) {
    const float radius = std::max(bounds_.radius(), 1e-3f);
    const glm::vec3 center = bounds_.center();
    light_.position = center + radius * 6.0f * glm::normalize(glm::vec3(0.6f, 1.0f, 0.8f));
    const bool demo_casters = options.model.empty() && (options.cascades > 0 || options.casters);
    // The ground under the lowest animated point, 12 radii on a side with a checker cell per
    // radius/2; with the demo's casters it runs 40 radii back so every cascade has ground.
    const float half = radius * 6.0f;
    const float back = demo_casters ? radius * 40.0f : half;
    ground_ = engine::upload(engine::make_plane(1.0f, 3.0f));
    ground_model_ = glm::scale(glm::translate(glm::mat4(1.0f), {center.x, bounds_.min.y, center.z - (back - half) * 0.5f}),
                               glm::vec3(half, 1.0f, (back + half) * 0.5f));
    if (demo_casters) {
        // Boxes beside the character at increasing distance, so each cascade has something.
        const float floor = bounds_.min.y;
        const glm::vec3 boxes[][2] = {{{1.1f, 0.5f, -0.6f}, {0.5f, 1.0f, 0.5f}},   {{-1.6f, 0.8f, -3.0f}, {0.6f, 1.6f, 0.6f}},
                                      {{2.2f, 1.0f, -7.0f}, {1.0f, 2.0f, 1.0f}},   {{-3.0f, 1.5f, -13.0f}, {1.4f, 3.0f, 1.4f}},
                                      {{3.5f, 2.0f, -22.0f}, {2.0f, 4.0f, 2.0f}}, {{-4.5f, 2.5f, -32.0f}, {2.5f, 5.0f, 2.5f}}};
        for (const auto& b : boxes) {
            const glm::vec3 position = center * glm::vec3(1, 0, 1) + glm::vec3(b[0].x, floor + b[0].y, b[0].z) * radius;
            const glm::vec3 size = b[1] * radius;
            Caster c;
            c.model = glm::scale(glm::translate(glm::mat4(1.0f), position), size);
            c.box.min = position - size * 0.5f;
            c.box.max = position + size * 0.5f;
            c.color = {0.75f, 0.72f, 0.68f, 1.0f};
            casters_.push_back(c);
        }
    }
    // Everything that casts or receives: the model's animated bounds, the boxes and the ground.
    scene_bounds_.min = bounds_.min;
    scene_bounds_.max = bounds_.max;
    for (const auto& c : casters_) {
        scene_bounds_.min = glm::min(scene_bounds_.min, c.box.min);
        scene_bounds_.max = glm::max(scene_bounds_.max, c.box.max);
    }
    for (const glm::vec2 corner : {glm::vec2(-1, -1), glm::vec2(1, 1)}) {
        const glm::vec3 p = glm::vec3(ground_model_ * glm::vec4(corner.x, 0.0f, corner.y, 1.0f));
        scene_bounds_.min = glm::min(scene_bounds_.min, p);
        scene_bounds_.max = glm::max(scene_bounds_.max, p);
    }
    if (options.cascades > 0) {
        shadow_settings_.count = options.cascades;
        shadow_settings_.lambda = options.lambda;
        shadow_settings_.resolution = options.shadow_size;
        shadow_settings_.stable = options.stable;
        if (const auto problem = shadow_settings_.validate(); !problem.empty()) throw Error(problem);
        // Depth is fitted to each cascade's range, so the bias follows the texel size.
        bias_.constant_texels = 1.0f;
        maps_ = std::make_unique<shadows::ShadowMapArray>(options.shadow_size, options.cascades);
        map_view_ = std::make_unique<shadows::ShadowMapView>(shaders, context.api());
        depth_programs_ = shadows::build_depth_programs(shaders, context.api());
        ground_shadows_ = shadows::ShadowUniforms(ground_program_);
        model_shadows_ = shadows::ShadowUniforms(skinned_.lit_program());
        show_cascades_ = options.show == SceneOptions::Show::cascades;
        // The shadowed range: the camera's, but not past where the scene ends.
        camera_.far_plane = std::min(camera_.far_plane, glm::length(camera_.position - center) + radius * 45.0f);
    }
    for (const auto& mesh : model_.meshes) slot_bounds_.push_back(animation::slot_bounds(mesh));
    skeleton_lines_ = std::make_unique<engine::SkeletonLines>(context, shaders, model_.skeleton);
    skeleton_visible_ = options.skeleton;
    gles_ = context.is_gles();
}

glm::vec2 Scene::project(const glm::vec3& world, int width, int height) const {
    const glm::vec4 clip = camera_.view_projection(float(width) / float(height)) * glm::vec4(world, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return {(ndc.x * 0.5f + 0.5f) * float(width), (0.5f - ndc.y * 0.5f) * float(height)};
}

void Scene::draw(float seconds, int width, int height) {
    animation::AnimatorInput input;
    input.base = {clip_, seconds, animation::Wrap::loop};
    draw(input, width, height);
}

void Scene::draw_static(const engine::Mesh& mesh, const glm::mat4& model, const glm::mat4& view,
                        const glm::mat4& projection, glm::vec4 color, bool textured) {
    const engine::Program& p = ground_program_;
    const glm::mat4 model_view = view * model;
    const glm::mat4 normal = glm::transpose(glm::inverse(model_view));
    glUniformMatrix4fv(p.uniform("uModel"), 1, GL_FALSE, glm::value_ptr(model));
    glUniformMatrix4fv(p.uniform("uModelView"), 1, GL_FALSE, glm::value_ptr(model_view));
    glUniformMatrix4fv(p.uniform("uProjection"), 1, GL_FALSE, glm::value_ptr(projection));
    glUniformMatrix4fv(p.uniform("uNormalMat"), 1, GL_FALSE, glm::value_ptr(normal));
    glUniform4fv(p.uniform("uColor"), 1, glm::value_ptr(color));
    glUniform1i(p.uniform("uUseTexture"), textured ? 1 : 0);
    mesh.draw();
}

void Scene::depth_pass() {
    const shadows::CascadeCamera cascade_camera = shadows::cascade_camera(camera_, aspect_);
    const glm::vec3 light_direction = glm::normalize(bounds_.center() - light_.position);
    cascade_set_ = shadows::compute_cascades(shadow_settings_, cascade_camera, light_direction, scene_bounds_);
    // This frame's pose, boxed from the palettes (the model sits at the origin).
    animation::Aabb model_box;
    for (std::size_t i = 0; i < model_.meshes.size(); ++i)
        model_box.add(animation::skinned_bounds(slot_bounds_[i], palettes_.meshes[i]));
    const auto triangles = [](const engine::Mesh& m) { return std::size_t(m.index_count() / 3); };
    std::size_t model_triangles = 0;
    for (const auto& mesh : model_.meshes) model_triangles += mesh.triangle_count();
    maps_->render(cascade_set_, bias_, [&](shadows::CascadeLayer& layer) {
        const shadows::Cascade& cascade = layer.cascade();
        auto& stats = stats_[std::size_t(layer.index())];
        stats = {};
        // Casters that cannot shadow what this cascade covers are not drawn into its layer. The
        // boxes are closed: their back faces would never be the nearest depth (the pass set
        // back-face culling up; it is on only here and in draw_with).
        glEnable(GL_CULL_FACE);
        for (const auto& c : casters_) {
            if (!layer.admit(c.box)) continue;
            shadows::set_depth_uniforms(depth_programs_.static_mesh, cascade.light_view_proj, c.model);
            box_.draw();
            ++stats.draws;
            stats.triangles += triangles(box_);
        }
        glDisable(GL_CULL_FACE);
        if (model_visible_ && layer.admit(model_box)) {
            const auto& depth = skinned_.depth_program();
            depth.use();
            glUniformMatrix4fv(depth.uniform("uLightViewProj"), 1, GL_FALSE, glm::value_ptr(cascade.light_view_proj));
            skinned_.draw_with(depth, palettes_, glm::mat4(1.0f), true);
            stats.draws += int(model_.meshes.size());
            stats.triangles += model_triangles;
        }
    });
}

void Scene::configure_shadows(const shadows::CascadeSettings& settings, const shadows::DepthBias& bias,
                              const shadows::ShadowSampling& sampling, int pcf_radius) {
    if (!maps_) return;
    if (const auto problem = settings.validate(); !problem.empty()) throw Error(problem);
    const bool rebuild = pcf_radius != pcf_radius_ || settings.count != shadow_settings_.count;
    if (settings.count != maps_->layers() || settings.resolution != maps_->resolution())
        maps_ = std::make_unique<shadows::ShadowMapArray>(settings.resolution, settings.count);
    shadow_settings_ = settings;
    bias_ = bias;
    sampling_ = sampling;
    pcf_radius_ = pcf_radius;
    if (rebuild) build_lit_programs();
}

void Scene::set_show_cascades(bool show) {
    if (!maps_ || show == show_cascades_) return;
    show_cascades_ = show;
    build_lit_programs();
}

void Scene::build_lit_programs() {
    const std::string defines = lit_defines(shadow_settings_.count, pcf_radius_, show_cascades_);
    skinned_.set_lit_defines(*shaders_, api_, defines);
    ground_program_ = engine::build_program(*shaders_, api_, {"lit.vert", "lit.frag", defines});
    ground_shadows_ = shadows::ShadowUniforms(ground_program_);
    model_shadows_ = shadows::ShadowUniforms(skinned_.lit_program());
}

engine::Image Scene::shadow_maps_image(int cell_size) const {
    if (!maps_) throw Error("--show shadowmaps: the scene has no shadows");
    return map_view_->render(*maps_, cell_size, cascade_set_.count);
}

void Scene::draw(const animation::AnimatorInput& input, int width, int height) {
    animator_.update(input);
    engine::compute_palettes(model_, animator_.models(), palettes_);
    aspect_ = float(width) / float(std::max(1, height));
    if (maps_) depth_pass();

    glClearColor(0.55f, 0.65f, 0.78f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    // Imported meshes are not always closed or consistently wound: draw both sides.
    glDisable(GL_CULL_FACE);
    const glm::mat4 view = camera_.view(), projection = camera_.projection(aspect_);

    // Nearest first, so early depth rejection spares the ground the pixels the character
    // and the boxes cover (its shading, shadow lookup included, is most of the frame).
    if (model_visible_) {
        if (maps_) model_shadows_.apply(cascade_set_, *maps_, 1, sampling_);
        if (wireframe_ && !gles_) glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        skinned_.draw(palettes_, glm::mat4(1.0f), view, projection, light_);
        if (wireframe_ && !gles_) glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    }
    ground_program_.use();
    const glm::vec3 light_view = glm::vec3(view * glm::vec4(light_.position, 1.0f));
    glUniform3fv(ground_program_.uniform("uLightPosViewSpace"), 1, glm::value_ptr(light_view));
    glUniform3f(ground_program_.uniform("uEmissive"), 0.0f, 0.0f, 0.0f);
    glUniform1f(ground_program_.uniform("uAmbient"), light_.ambient);
    glUniform1f(ground_program_.uniform("uDiffuse"), light_.diffuse);
    glUniform1f(ground_program_.uniform("uSpecular"), 0.0f);
    glUniform1f(ground_program_.uniform("uShininess"), light_.shininess);
    glUniform1i(ground_program_.uniform("uTexture"), 0);
    if (maps_) ground_shadows_.apply(cascade_set_, *maps_, 1, sampling_);
    for (const auto& c : casters_) draw_static(box_, c.model, view, projection, c.color, false);
    ground_texture_.bind(0);
    draw_static(ground_, ground_model_, view, projection, glm::vec4(1.0f), true);

    if (skeleton_visible_) skeleton_lines_->draw(animator_.models(), glm::mat4(1.0f), projection * view);
}

}  // namespace sinew::viewer
