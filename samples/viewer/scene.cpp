#include "model_file.hpp"
#include "retarget_file.hpp"
#include "scene.hpp"

#include <sinew/animation/aim_ik.hpp>
#include <sinew/animation/bounds.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/engine/geometry.hpp>
#include <sinew/import/load.hpp>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>


namespace sinew::viewer {

SceneOptions parse_scene_options(cli::Args& args) {
    SceneOptions o;
    const bool demo = args.flag("--demo");
    if (const auto clip = args.value("--clip")) {
        if (clip->empty()) throw Error("--clip: empty (a clip's name or index)");
        o.clip = *clip;
    }
    o.camera = samples::parse_camera(args);
    o.skeleton = args.flag("--skeleton");
    o.skinning = parse_skinning("--skinning", args.value_or("--skinning", "linear"));
    if (auto v = args.value("--cascades")) o.cascades = cli::parse_int("--cascades", *v, 0, shadows::max_cascades);
    // Flags that only shape shadows; the first given is remembered for render to refuse
    // without --cascades.
    auto shadow_flag = [&](const char* flag) {
        if (o.shadow_flag.empty()) o.shadow_flag = flag;
    };
    if (auto v = args.value("--lambda")) {
        shadow_flag("--lambda");
        o.lambda = float(cli::parse_double("--lambda", *v));
        if (o.lambda < 0.0f || o.lambda > 1.0f) throw Error("--lambda: '" + *v + "' is outside 0..1");
    }
    if (auto v = args.value("--shadow-size")) {
        shadow_flag("--shadow-size");
        o.shadow_size = cli::parse_int("--shadow-size", *v, 16, 8192);
    }
    if (auto v = args.value("--pcf")) {
        shadow_flag("--pcf");
        o.pcf_radius = cli::parse_int("--pcf", *v, 0, shadows::max_pcf_radius);
    }
    if (auto v = args.value("--shadow-cache")) {
        shadow_flag("--shadow-cache");
        o.shadow_cache = cli::parse_int("--shadow-cache", *v, 1, 1000);
    }
    if (auto v = args.value("--pcss")) {
        shadow_flag("--pcss");
        o.pcss_light_size = float(cli::parse_double("--pcss", *v));
        if (!(o.pcss_light_size > 0.0f) || !std::isfinite(o.pcss_light_size))
            throw Error("--pcss: light size '" + *v + "' must be positive and finite");
    }
    if (args.flag("--unstable")) {
        shadow_flag("--unstable");
        o.stable = false;
    }
    o.casters = args.flag("--casters");
    if (auto v = args.value("--show")) {
        if (*v == "lit") o.show = SceneOptions::Show::lit;
        else if (*v == "cascades") o.show = SceneOptions::Show::cascades;
        else if (*v == "shadowmaps") o.show = SceneOptions::Show::shadowmaps;
        else if (*v == "texel-density") o.show = SceneOptions::Show::texel_density;
        else throw Error("--show: '" + *v + "' is not lit, cascades, shadowmaps or texel-density");
        if (o.show != SceneOptions::Show::lit && o.cascades == 0) o.cascades = 4;
    }
    o.motion = args.flag("--motion");
    if (o.motion && !demo) throw Error("--motion: only with --demo (its walk carries the motion)");
    o.retarget = args.value_or("--retarget", "");
    o.map = args.value_or("--map", "");
    if (!o.map.empty() && o.retarget.empty()) throw Error("--map: only with --retarget SOURCE");
    if (o.motion && !o.retarget.empty()) throw Error("--motion: not with --retarget (the motion is the demo walk's)");
    // --clip picks the source's clip; the retargeted model has that one only.
    if (!o.retarget.empty()) o.retarget_clip = std::exchange(o.clip, std::string());
    if (!demo) {
        auto model = args.positional();
        if (!model) throw Error("needs a MODEL file or --demo");
        o.model = *model;
    }
    return o;
}

namespace {

animation::Model load_model(const SceneOptions& options) {
    animation::Model model;
    if (options.model.empty()) {
        model = demo::make_character();
    } else {
        import::Options import_options;
        import_options.max_palette_joints = std::size_t(std::max(1, engine::palette_capacity()));
        model = viewer::load_model_file(options.model, import_options);
    }
    if (!options.retarget.empty())
        std::fputs(retarget_model(model, {options.retarget, options.map, options.retarget_clip}).c_str(), stdout);
    return model;
}

renderer::ShadowSettings shadow_settings(const SceneOptions& options) {
    renderer::ShadowSettings s;
    s.cascades = options.cascades;
    s.lambda = options.lambda;
    s.resolution = options.shadow_size;
    s.stable = options.stable;
    s.pcf_radius = options.pcf_radius;
    s.cache_interval = options.shadow_cache;
    s.pcss_light_size = options.pcss_light_size;
    // Depth is fitted to each cascade's range, so the bias follows the texel size.
    s.bias.constant_texels = 1.0f;
    return s;
}

raster::Image checker(int size, int cells) {
    raster::Image image(size, size);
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

// With --motion (the demo only): the walk's root motion for the clip named "walk".
std::vector<animation::MotionTrack> scene_motions(const animation::Model& model, const SceneOptions& options) {
    std::vector<animation::MotionTrack> motions;
    if (!options.motion) return motions;
    motions.resize(model.clips.size());
    for (std::size_t c = 0; c < model.clips.size(); ++c)
        if (model.clips[c].name() == "walk") motions[c] = demo::make_walk_motion();
    return motions;
}

// The demo's procedural turn, in radians a second: straight over the step, then a quarter turn
// left between 3.6 s and 5.6 s, easing in and out over 0.4 s (a smooth step, whose ramps add
// half their length each), then straight again.
float turn_rate(double t) {
    constexpr double begin = 3.6, end = 5.6, ease = 0.4;
    const double in = std::clamp((t - begin) / ease, 0.0, 1.0), out = std::clamp((end - t) / ease, 0.0, 1.0);
    const double s = std::min(in, out);
    return float(glm::half_pi<double>() / (end - begin - ease) * s * s * (3.0 - 2.0 * s));
}

}  // namespace

Scene::Scene(engine::Context& context, const engine::ShaderLibrary& shaders, const SceneOptions& options)
    : model_(load_model(options)),
      clip_(find_clip(model_, options.clip)),
      bounds_(samples::animated_bounds(model_, clip_)),
      camera_(samples::frame_camera(bounds_, options.camera, 1.25f)),
      motions_(scene_motions(model_, options)),
      animator_(model_, motions_),
      skinned_(context, model_, options.skinning),
      palettes_(engine::make_palettes(model_, options.skinning)),
      box_(engine::upload(engine::make_cube())),
      ground_texture_(checker(256, 8)),
      renderer_(context, shaders, shadow_settings(options),
                {.cascade_tint = options.show == SceneOptions::Show::cascades,
                 .texel_density = options.show == SceneOptions::Show::texel_density,
                 .skeleton = options.skeleton}) {
    const float radius = std::max(bounds_.radius(), 1e-3f);
    const glm::vec3 center = bounds_.center();
    light_position_ = center + radius * 6.0f * glm::normalize(glm::vec3(0.6f, 1.0f, 0.8f));
    const bool demo_casters = options.model.empty() && (options.cascades > 0 || options.casters);
    // The ground under the lowest animated point, 12 radii on a side with a checker cell per
    // radius/2; with the demo's casters it runs 40 radii back so every cascade has ground.
    const float half = radius * 6.0f;
    const float back = demo_casters ? radius * 40.0f : half;
    const glm::mat4 ground_model =
        glm::scale(glm::translate(glm::mat4(1.0f), {center.x, bounds_.min.y, center.z - (back - half) * 0.5f}),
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
            renderer::StaticMesh box;
            box.mesh = &box_;
            box.material.color = {0.75f, 0.72f, 0.68f, 1.0f};
            box.world = glm::scale(glm::translate(glm::mat4(1.0f), position), size);
            box.bounds.min = position - size * 0.5f;
            box.bounds.max = position + size * 0.5f;
            box.closed = true;
            statics_.push_back(box);
        }
    }
    if (options.motion) {
        motion_ = true;
        // The walk starts behind the step, crosses it, turns left and goes on.
        start_ = glm::vec3(0.0f, 0.0f, -1.7f);
        renderer::StaticMesh step;
        step.mesh = &box_;
        step.material.color = {0.62f, 0.66f, 0.74f, 1.0f};
        const glm::vec3 step_center(0.0f, 0.07f, 0.25f), step_size(1.6f, 0.14f, 0.9f);
        step.world = glm::scale(glm::translate(glm::mat4(1.0f), step_center), step_size);
        step.bounds.min = step_center - step_size * 0.5f;
        step.bounds.max = step_center + step_size * 0.5f;
        step.closed = true;
        statics_.push_back(step);
        // The look target: a small bright box, moved every frame.
        renderer::StaticMesh marker;
        marker.mesh = &box_;
        marker.material.color = {0.95f, 0.35f, 0.2f, 1.0f};
        marker.material.emissive = {0.4f, 0.1f, 0.05f};
        marker.casts = false;
        marker_ = statics_.size();
        statics_.push_back(marker);
        const animation::Skeleton& sk = model_.skeleton;
        pelvis_ = sk.find("hips");
        for (const char* side : {"l_", "r_"}) {
            const std::string s(side);
            legs_.push_back({sk.find((s + "thigh").c_str()), sk.find((s + "shin").c_str()), sk.find((s + "foot").c_str()),
                             {1.0f, 0.0f, 0.0f}, 0.0f});
            toes_.push_back(sk.find((s + "toe").c_str()));
        }
        look_chain_ = {sk.find("spine"), sk.find("chest"), sk.find("neck"), sk.find("head")};
        look_weights_ = {0.15f, 0.2f, 0.35f, 1.0f};
        locals_.resize(sk.size());
        models_.resize(sk.size());
    }
    // In tiles of about 2 radii a side: the renderer draws a tile that no caster's shadow
    // reaches without the shadow lookups.
    const glm::ivec2 tiles(6, std::max(1, int(std::lround((back + half) / (2.0f * radius)))));
    ground_.reserve(std::size_t(tiles.x * tiles.y));
    for (int z = 0; z < tiles.y; ++z)
        for (int x = 0; x < tiles.x; ++x) {
            const engine::MeshData tile = engine::make_plane_tile(1.0f, 3.0f, tiles, {x, z});
            ground_.push_back(engine::upload(tile));
            renderer::StaticMesh ground;
            ground.mesh = &ground_.back();
            ground.material.texture = &ground_texture_;
            ground.world = ground_model;
            ground.casts = false;  // nothing lies below it
            for (const engine::StaticVertex& v : tile.vertices)
                ground.bounds.add(glm::vec3(ground_model * glm::vec4(v.position, 1.0f)));
            statics_.push_back(ground);
        }
    // Everything that casts or receives: the model's animated bounds, the boxes and the ground.
    scene_bounds_.min = bounds_.min;
    scene_bounds_.max = bounds_.max;
    for (const auto& m : statics_) scene_bounds_.add(m.bounds);
    if (motion_) {
        // The shadowed scene reaches along the first eight seconds of the path: the character's
        // box turned any way about its feet at each place, and the look target ahead of it.
        const glm::vec3 reach(glm::length(glm::vec2(std::max(-bounds_.min.x, bounds_.max.x),
                                                    std::max(-bounds_.min.z, bounds_.max.z))));
        for (int k = 0; k <= 32; ++k) {
            const glm::mat4 world = glm::translate(glm::mat4(1.0f), start_) * animation::to_matrix(path(0.25f * float(k)));
            const glm::vec3 at(world[3]);
            scene_bounds_.add(shadows::Aabb{at + glm::vec3(-reach.x, bounds_.min.y, -reach.z),
                                            at + glm::vec3(reach.x, bounds_.max.y, reach.z)});
            scene_bounds_.add(glm::vec3(world * glm::vec4(0.0f, 2.2f, 2.5f, 1.0f)));
        }
    }
    if (options.cascades > 0) {
        // The shadowed range: the camera's, but not past where the scene ends.
        camera_.far_plane = std::min(camera_.far_plane, glm::length(camera_.position - center) + radius * 45.0f);
    }
    base_camera_ = camera_;
}

// The height of what is under a world point: the ground (y = 0 under the demo) or the top of a
// closed box low enough to step on, reached over 15 cm each side of the box's border (a smooth
// step of the distance inside its footprint), so a swinging foot that crosses the border rises
// or sinks with its motion instead of jumping by the box's height in a frame. Measured on the
// --motion path at 60 frames a second, the largest move of an ankle in a frame: 4.3 cm (3.5 cm
// for a swinging foot on flat ground); with a hard border 15 cm, with 6 cm and 10 cm each side
// 6.8 cm and 5.1 cm.
float Scene::ground_height(glm::vec3 p) const {
    constexpr float edge = 0.15f;
    float height = 0.0f;
    for (std::size_t i = 0; i < statics_.size(); ++i) {
        const auto& m = statics_[i];
        if (!m.closed || i == marker_ || m.bounds.empty() || m.bounds.max.y > 0.4f) continue;
        const auto& b = m.bounds;
        const float inside = std::min({p.x - b.min.x, b.max.x - p.x, p.z - b.min.z, b.max.z - p.z});
        const float s = std::clamp((inside + edge) / (2.0f * edge), 0.0f, 1.0f);
        height = std::max(height, b.max.y * s * s * (3.0f - 2.0f * s));
    }
    return height;
}

animation::Motion Scene::path(float seconds) {
    const double h = 1.0 / 60.0;
    // Only the walk travels (and turns); any other clip stands where it starts.
    const bool walking = clip_ >= 0 && std::size_t(clip_) < motions_.size() && !motions_[std::size_t(clip_)].times().empty();
    if (!walking) return {};
    // One step: the walk's root motion through the animator, turned by the procedural yaw,
    // half before and half after the step so the path bends evenly.
    auto step = [&](double a, double b) {
        animation::AnimatorInput from, to;
        from.base = {clip_, float(a), animation::Wrap::loop};
        to.base = {clip_, float(b), animation::Wrap::loop};
        const float half = 0.5f * turn_rate(0.5 * (a + b)) * float(b - a);
        return animation::compose(animation::Motion{glm::vec3(0.0f), half},
                                  animation::compose(animator_.root_motion(from, to), animation::Motion{glm::vec3(0.0f), half}));
    };
    const double t = std::max(0.0, double(seconds));
    if (double(path_steps_) * h > t) {
        path_steps_ = 0;
        path_ = {};
    }
    while (double(path_steps_ + 1) * h <= t) {
        path_ = animation::compose(path_, step(double(path_steps_) * h, double(path_steps_ + 1) * h));
        ++path_steps_;
    }
    return animation::compose(path_, step(double(path_steps_) * h, t));
}

void Scene::apply_motion(float seconds) {
    const animation::Skeleton& sk = model_.skeleton;
    world_ = glm::translate(glm::mat4(1.0f), start_) * animation::to_matrix(path(seconds));
    const auto locals = animator_.locals();
    const auto models = animator_.models();
    std::copy(locals.begin(), locals.end(), locals_.begin());
    std::copy(models.begin(), models.end(), models_.begin());
    // Each foot on what is under its ankle or its toe, whichever is higher.
    for (std::size_t i = 0; i < legs_.size(); ++i) {
        const glm::vec3 ankle(world_ * models_[std::size_t(legs_[i].ankle)][3]);
        const glm::vec3 toe(world_ * models_[std::size_t(toes_[i])][3]);
        legs_[i].ground = std::max(ground_height(ankle), ground_height(toe));
    }
    if (foot_placement_) animation::FootPlacementJob{&sk, pelvis_, legs_, 0.0f, {0, 0, 1}, 1.0f, locals_, models_}.run();
    // The target wanders in front of the character, left and right, up and down.
    const glm::vec3 position(world_[3]);
    const glm::vec3 target_model(1.4f * std::sin(0.9f * seconds), 1.45f + 0.35f * std::sin(1.7f * seconds + 1.0f), 2.2f);
    look_target_ = glm::vec3(world_ * glm::vec4(target_model, 1.0f));
    if (look_at_)
        animation::AimChainJob{&sk, look_chain_, look_weights_, target_model, {0, 0, 1}, {0, 0.08f, 0.1f}, {0, 1, 0},
                               {0, 1, 0}, 0.0f, locals_, models_}
            .run();
    auto& marker = statics_[marker_];
    const glm::vec3 size(0.12f);
    marker.world = glm::scale(glm::translate(glm::mat4(1.0f), look_target_), size);
    marker.bounds = {look_target_ - size * 0.5f, look_target_ + size * 0.5f};
    // The camera keeps its framing, following the character.
    camera_.position = base_camera_.position + position;
    camera_.target = base_camera_.target + position;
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

void Scene::set_skeleton_visible(bool visible) {
    renderer::View view = renderer_.view();
    view.skeleton = visible;
    renderer_.set_view(view);
}

void Scene::set_wireframe(bool wireframe) {
    renderer::View view = renderer_.view();
    view.wireframe = wireframe;
    renderer_.set_view(view);
}

void Scene::set_show_cascades(bool show) {
    if (!renderer_.has_shadows()) return;
    renderer::View view = renderer_.view();
    view.cascade_tint = show;
    renderer_.set_view(view);
}

void Scene::configure_shadows(const renderer::ShadowSettings& settings) {
    if (renderer_.has_shadows()) renderer_.configure(settings);
}

void Scene::animate(const animation::AnimatorInput& input) {
    animator_.update(input);
    if (motion_) apply_motion(input.base.time);
}

void Scene::draw(const animation::AnimatorInput& input, int width, int height) {
    animate(input);
    engine::compute_palettes(model_, joint_models(), palettes_);
    const renderer::Character character{&skinned_, &palettes_, world_, true, true, {}, joint_models()};
    renderer::Frame frame;
    frame.camera = camera_;
    frame.light = {light_position_, glm::normalize(bounds_.center() - light_position_)};
    frame.width = width;
    frame.height = height;
    if (model_visible_) frame.characters = {&character, 1};
    frame.meshes = statics_;
    frame.scene_bounds = scene_bounds_;
    renderer_.render(frame);
}

}  // namespace sinew::viewer
