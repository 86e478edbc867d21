// sinew bake (--demo | MODEL) --out DIR: the lightmap of a static scene through sinew::lightmap
// (DIR/lightmap.exr, float, and DIR/lightmap.png, the 8-bit preview). --demo is the demo's
// ground and boxes (09_lightmaps' scene); a MODEL's meshes that no clip moves, at the rest pose,
// under a sun (--sun X,Y,Z, its direction) and optionally a point light (--point X,Y,Z,I).
#include "commands.hpp"
#include "../common/output_folder.hpp"
#include "progress.hpp"

#include <sinew/animation/model_pose.hpp>
#include <sinew/import/load.hpp>
#include <sinew/lightmap/bake.hpp>
#include <sinew/lightmap/output.hpp>

#include <cmath>
#include <cstdio>

namespace sinew::viewer {

namespace {

// A model's static meshes in world space at the rest pose (all of them with --all-meshes):
// those that every clip leaves where the rest pose puts them, sampled at four times each.
lightmap::Scene model_scene(const std::string& path, bool all_meshes, bool skip_degenerate, std::size_t& skipped) {
    const animation::Model model = import::load(path);
    const auto posed = animation::pose_model(model, -1, 0.0f);
    std::vector<bool> moves(model.meshes.size(), false);
    for (std::size_t c = 0; c < model.clips.size() && !all_meshes; ++c)
        for (const float f : {0.0f, 0.33f, 0.66f, 1.0f}) {
            const auto at = animation::pose_model(model, int(c), f * model.clips[c].duration(), animation::SkinningMethod::linear,
                                                  animation::Wrap::clamp);
            for (std::size_t m = 0; m < model.meshes.size(); ++m)
                for (std::size_t v = 0; v < at[m].positions.size() && !moves[m]; ++v)
                    moves[m] = glm::length(at[m].positions[v] - posed[m].positions[v]) > 1e-5f * (1.0f + glm::length(posed[m].positions[v]));
        }
    lightmap::Scene scene;
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        const auto& mesh = model.meshes[m];
        if (moves[m]) continue;
        lightmap::Mesh out;
        out.name = mesh.name.empty() ? "mesh " + std::to_string(m) : mesh.name;
        out.positions = posed[m].positions;
        for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
            const glm::vec3 a = out.positions[mesh.indices[3 * t]], b = out.positions[mesh.indices[3 * t + 1]],
                            c = out.positions[mesh.indices[3 * t + 2]];
            const float edges = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
            if (skip_degenerate && !(glm::length(glm::cross(b - a, c - a)) > 1e-6f * edges * edges)) {
                ++skipped;
                continue;
            }
            out.indices.insert(out.indices.end(), mesh.indices.begin() + std::ptrdiff_t(3 * t),
                               mesh.indices.begin() + std::ptrdiff_t(3 * t + 3));
        }
        scene.meshes.push_back(std::move(out));
    }
    if (scene.meshes.empty())
        throw Error("import: " + path + ": no static meshes (every mesh moves in some clip; --all-meshes bakes them at the rest pose)");
    return scene;
}

// Texels over a model's surface when --density is not given (the demo scene has about 44K).
constexpr double model_texels = 65536.0;

glm::vec3 vector_flag(const std::string& flag, const std::string& text) {
    const auto v = cli::parse_numbers(flag, text, 3);
    return {float(v[0]), float(v[1]), float(v[2])};
}

}  // namespace

int bake_command(cli::Args& args) {
    const bool demo = args.flag("--demo");
    const auto out = args.value("--out");
    lightmap::BakeSettings settings = lightmap::demo_bake_settings();
    const auto density = args.value("--density");
    if (density) settings.atlas.texels_per_unit = float(cli::parse_double("--density", *density));
    if (auto v = args.value("--ao")) settings.ao_samples = cli::parse_int("--ao", *v, 0, 4096);
    if (auto v = args.value("--threads")) settings.threads = cli::parse_int("--threads", *v, 1, 256);
    const auto sun = args.value("--sun");
    const auto point = args.value("--point");
    const bool all_meshes = args.flag("--all-meshes");
    const bool skip_degenerate = args.flag("--skip-degenerate");
    const auto model = demo ? std::nullopt : args.positional();
    args.finish();
    if (!out) throw Error("needs --out DIR");
    if (!demo && !model) throw Error("needs a MODEL file or --demo");

    // Before the bake, which can take a while: can the results be written at all?
    samples::OutputFolder folder(*out, "--out");

    std::size_t skipped = 0;
    lightmap::Scene scene = demo ? lightmap::demo_scene() : model_scene(*model, all_meshes, skip_degenerate, skipped);
    if (!demo) {
        scene.suns.push_back({glm::normalize(sun ? vector_flag("--sun", *sun) : glm::vec3(-0.6f, -1.0f, -0.8f)), glm::vec3(0.9f)});
        if (point) {
            const auto v = cli::parse_numbers("--point", *point, 4);
            scene.points.push_back({{float(v[0]), float(v[1]), float(v[2])}, glm::vec3(float(v[3]))});
        }
    } else if (sun || point) {
        throw Error("--sun and --point are for a MODEL; the demo has its own lights");
    }
    if (skipped > 0) std::printf("skipped %zu degenerate triangles\n", skipped);
    if (!demo && !density) {
        // The demo's 8 texels a metre would be 67M texels for a model in centimetres (hours of
        // rays) and a few dozen for one in kilometres: a model gets the density that gives its
        // surface about as many texels as the demo's.
        settings.atlas.texels_per_unit = lightmap::texel_density_for(scene, model_texels);
        std::printf("density %.3g texels per unit (about %.0f texels over the model's surface; --density to choose)\n",
                    double(settings.atlas.texels_per_unit), model_texels);
    }

    {
        Progress progress("bake", 100);
        settings.progress = [&progress](float done) { progress.step(int(std::lround(done * 100.0f))); };
        const lightmap::Lightmap map = lightmap::bake(scene, settings);
        settings.progress = nullptr;
        lightmap::write_lightmap(map, folder.path(), "lightmap", lightmap::bake_hash(scene, settings));
        folder.commit();
        const double rays = double(map.stats.shadow_rays + map.stats.ao_rays + map.stats.bounce_rays);
        std::printf("wrote %s/lightmap.exr and lightmap.png: %dx%d atlas, %zu charts, %llu texels, %.2fM rays in %.2f s "
                    "(%d threads, %.2fM rays/s)\n",
                    out->c_str(), map.width(), map.height(), map.atlas.charts.size(),
                    static_cast<unsigned long long>(map.stats.texels), rays * 1e-6, map.stats.seconds, map.stats.threads,
                    rays / std::max(map.stats.seconds, 1e-9) * 1e-6);
    }
    return 0;
}

}  // namespace sinew::viewer
