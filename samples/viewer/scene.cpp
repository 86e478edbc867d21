#include "scene.hpp"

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
    return import::load(options.model, import_options);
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
      skinned_(context, shaders, model_),
      palettes_(engine::make_palettes(model_)),
      ground_program_(engine::build_program(shaders, context.api(), {"lit.vert", "lit.frag"})),
      ground_(engine::upload(engine::make_plane(1.0f, 3.0f))),
      ground_texture_(checker(256, 8), {GL_REPEAT, GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, true}) {
    const float radius = std::max(bounds_.radius(), 1e-3f);
    const glm::vec3 center = bounds_.center();
    light_.position = center + radius * 6.0f * glm::normalize(glm::vec3(0.6f, 1.0f, 0.8f));
    // The ground under the lowest animated point, 12 radii on a side, a checker cell per radius/2.
    const float half = radius * 6.0f;
    ground_model_ = glm::scale(glm::translate(glm::mat4(1.0f), {center.x, bounds_.min.y, center.z}), glm::vec3(half));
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

void Scene::draw(const animation::AnimatorInput& input, int width, int height) {
    animator_.update(input);
    engine::compute_palettes(model_, animator_.models(), palettes_);

    glClearColor(0.55f, 0.65f, 0.78f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    // Imported meshes are not always closed or consistently wound: draw both sides.
    glDisable(GL_CULL_FACE);
    const float aspect = float(width) / float(std::max(1, height));
    const glm::mat4 view = camera_.view(), projection = camera_.projection(aspect);

    ground_program_.use();
    const glm::mat4 model_view = view * ground_model_;
    const glm::mat4 normal = glm::transpose(glm::inverse(model_view));
    glUniformMatrix4fv(ground_program_.uniform("uModelView"), 1, GL_FALSE, glm::value_ptr(model_view));
    glUniformMatrix4fv(ground_program_.uniform("uProjection"), 1, GL_FALSE, glm::value_ptr(projection));
    glUniformMatrix4fv(ground_program_.uniform("uNormalMat"), 1, GL_FALSE, glm::value_ptr(normal));
    const glm::vec3 light_view = glm::vec3(view * glm::vec4(light_.position, 1.0f));
    glUniform3fv(ground_program_.uniform("uLightPosViewSpace"), 1, glm::value_ptr(light_view));
    glUniform4f(ground_program_.uniform("uColor"), 1.0f, 1.0f, 1.0f, 1.0f);
    glUniform3f(ground_program_.uniform("uEmissive"), 0.0f, 0.0f, 0.0f);
    glUniform1f(ground_program_.uniform("uAmbient"), light_.ambient);
    glUniform1f(ground_program_.uniform("uDiffuse"), light_.diffuse);
    glUniform1f(ground_program_.uniform("uSpecular"), 0.0f);
    glUniform1f(ground_program_.uniform("uShininess"), light_.shininess);
    glUniform1i(ground_program_.uniform("uUseTexture"), 1);
    glUniform1i(ground_program_.uniform("uTexture"), 0);
    ground_texture_.bind(0);
    ground_.draw();

    if (!model_visible_) return;
    if (wireframe_ && !gles_) glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    skinned_.draw(palettes_, glm::mat4(1.0f), view, projection, light_);
    if (wireframe_ && !gles_) glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    if (skeleton_visible_) skeleton_lines_->draw(animator_.models(), glm::mat4(1.0f), projection * view);
}

}  // namespace sinew::viewer
