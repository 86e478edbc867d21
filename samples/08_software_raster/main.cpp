// The handbook's last chapter, how OpenGL works underneath: a model posed by the CPU skinning
// and drawn by the software rasterizer (engine/raster.hpp), with no GL context at all.
//
//   08_software_raster [MODEL | --demo] [--clip C] [--mode flat|gouraud|wireframe|mask]
//                      [--camera auto|x,y,z] plus the common flags (always headless)
//
// Frame k is the clip at T + k/F, framed like `sinew render` frames it.
#include "framing.hpp"
#include "sample.hpp"

#include <sinew/animation/model_pose.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/import/load.hpp>
#include <sinew/raster/raster.hpp>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>

namespace {

using namespace sinew;

constexpr std::string_view sample_name = "08_software_raster";

raster::ShadeMode parse_mode(const std::string& text) {
    if (text == "flat") return raster::ShadeMode::flat;
    if (text == "gouraud") return raster::ShadeMode::gouraud;
    if (text == "wireframe") return raster::ShadeMode::wireframe;
    if (text == "mask") return raster::ShadeMode::mask;
    throw Error("--mode: '" + text + "' is not flat, gouraud, wireframe or mask");
}

raster::Color to_color(glm::vec4 c) {
    const auto channel = [](float v) { return std::uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
    return {channel(c.r), channel(c.g), channel(c.b), 255};
}

// Flags first: until a flag is taken, Args reads its value as a positional argument.
struct Choices {
    std::string clip;
    raster::ShadeMode mode = raster::ShadeMode::flat;
    std::optional<glm::vec3> camera;
    std::optional<std::string> file;  // empty: the demo character
};

Choices parse_choices(cli::Args& args) {
    Choices c;
    c.clip = args.value_or("--clip", "");
    c.mode = parse_mode(args.value_or("--mode", "flat"));
    c.camera = samples::parse_camera(args);
    const bool demo = args.flag("--demo");
    c.file = args.positional();
    if (demo && c.file) throw Error("give a MODEL file or --demo, not both");
    return c;
}

animation::Model load_model(const Choices& choices) {
    if (!choices.file) return demo::make_character();
    // No uniform array to fit: keep every mesh whole.
    import::Options options;
    options.max_palette_joints = 1024;
    return import::load(*choices.file, options);
}

class SoftwareRaster final : public samples::SoftwareSample {
public:
    SoftwareRaster(const samples::SampleOptions& options, const Choices& choices)
        : model_(load_model(choices)),
          clip_(samples::find_clip(model_, choices.clip)),
          mode_(choices.mode),
          // No ground to show: the figure fills the frame.
          camera_(samples::frame_camera(samples::animated_bounds(model_, clip_), choices.camera, 1.05f)),
          target_(options.size.width, options.size.height) {
        for (const auto& warning : model_.warnings)
            std::fprintf(stderr, "%.*s: warning: %s\n", int(sample_name.size()), sample_name.data(), warning.c_str());
    }

    raster::Image render(const samples::Frame& frame) override {
        const bool mask = mode_ == raster::ShadeMode::mask;
        target_.clear(mask ? raster::Color{0, 0, 0, 255} : raster::Color{20, 20, 26, 255});
        const auto posed = animation::pose_model(model_, clip_, float(frame.time));
        const glm::mat4 view_projection = camera_.view_projection(float(frame.width) / float(frame.height));
        raster::RasterOptions options;
        options.mode = mode_;
        // The light of `sinew render`: above, to the right and in front of the model.
        options.light_direction = glm::normalize(glm::vec3(0.6f, 1.0f, 0.8f));
        options.ambient = 0.25f;
        // Imported meshes are not always closed or consistently wound: filled modes draw both
        // sides like the GL scene does; the wireframe shows front faces only, to stay legible.
        options.cull_back_faces = mode_ == raster::ShadeMode::wireframe;
        for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
            const auto& mesh = model_.meshes[m];
            options.base = {255, 255, 255, 255};
            if (!mask && mesh.material >= 0 && std::size_t(mesh.material) < model_.materials.size())
                options.base = to_color(model_.materials[std::size_t(mesh.material)].base_color);
            // World space already: pose_model applies every node up to the scene root.
            raster::render_mesh(target_, {posed[m].positions, posed[m].normals, mesh.indices}, view_projection,
                                glm::mat4(1.0f), options);
        }
        return target_.color;
    }

private:
    animation::Model model_;
    int clip_ = -1;
    raster::ShadeMode mode_ = raster::ShadeMode::flat;
    engine::Camera camera_;
    raster::RasterTarget target_;
};

}  // namespace

int main(int argc, char** argv) {
    return samples::run_software_sample(argc, argv, sample_name,
                                        [](const samples::SampleOptions& options, cli::Args& args) {
                                            return std::make_unique<SoftwareRaster>(options, parse_choices(args));
                                        },
                                        "[MODEL | --demo] [--clip C] [--mode flat|gouraud|wireframe|mask] [--camera auto|x,y,z]");
}
