// sinew info (MODEL | --demo): what the importer makes of a file (joints, clips with their
// float tracks and events and their runtime clip's size and error, meshes, materials).
#include "commands.hpp"
#include "model_file.hpp"

#include <sinew/animation/compressed_clip.hpp>
#include <sinew/animation/track_triggering.hpp>
#include <sinew/demo/character.hpp>
#include <sinew/import/load.hpp>

#include <cstdio>
#include <string>

namespace sinew::viewer {

int info_command(cli::Args& args) {
    const bool demo = args.flag("--demo");
    const auto max_palette = args.value("--max-palette");
    const auto influences = args.value("--influences");
    auto path = args.positional();
    args.finish();
    if (demo && path) throw Error("give a MODEL file or --demo, not both");
    if (!demo && !path) throw Error("needs a model file or --demo: sinew info (MODEL | --demo)");
    if (demo && (max_palette || influences)) throw Error(std::string(max_palette ? "--max-palette" : "--influences") + ": only for a MODEL file");
    import::Options options;
    if (max_palette) options.max_palette_joints = std::size_t(cli::parse_int("--max-palette", *max_palette, 2, 65535));
    if (influences) options.max_influences = cli::parse_int("--influences", *influences, 1, 8);
    const animation::Model model = demo ? sinew::demo::make_character() : load_model_file(*path, options);
    const animation::Skeleton& skeleton = model.skeleton;

    std::printf("model %s\n", demo ? "demo character" : path->c_str());
    std::printf("joints %zu\n", skeleton.size());
    const std::vector<int> depth = skeleton.depths();
    for (std::size_t j = 0; j < skeleton.size(); ++j)
        std::printf("  %4zu %*s%s\n", j, 2 * depth[j], "", skeleton.name(j).c_str());

    std::printf("clips %zu\n", model.clips.size());
    for (std::size_t i = 0; i < model.clips.size(); ++i) {
        const animation::Clip& c = model.clips[i];
        std::size_t animated = 0;
        for (std::size_t j = 0; j < c.joint_count(); ++j)
            if (c.translation(j).size() || c.rotation(j).size() || c.scale(j).size()) ++animated;
        std::printf("  %zu '%s' %.6g s, %zu joints animated, keys T %zu R %zu S %zu, %zu bytes\n", i,
                    c.name().c_str(), double(c.duration()), animated, c.key_count(animation::Channel::translation),
                    c.key_count(animation::Channel::rotation), c.key_count(animation::Channel::scale),
                    c.key_bytes() + c.header_bytes());
        // The runtime clip at the default tolerance: its size against the float clip's and
        // its measured error.
        const animation::CompressedClip runtime = animation::compress_clip(c, skeleton);
        const animation::ClipError error = animation::measure_clip_error(c, runtime, skeleton);
        const std::size_t raw = c.key_bytes() + c.header_bytes();
        std::printf("    runtime clip: %zu bytes (%.2f : 1), max error %.3g (tolerance %.3g)\n", runtime.bytes(),
                    double(raw) / double(runtime.bytes()), double(error.max), double(runtime.tolerance()));
        // Events: each float track's edges through 0.5 over one loop, as the triggering job
        // reports them to a game playing the clip forward.
        for (const animation::FloatTrack& track : c.float_tracks()) {
            std::printf("    float track '%s': %zu %s keys, events", track.name().c_str(), track.size(),
                        track.interpolation() == animation::Interpolation::step ? "step" : "linear");
            animation::TrackEdge edges[64];
            std::size_t count = 0;
            bool truncated = false;
            animation::TrackTriggeringJob{&track, c.duration(), animation::Wrap::loop, 0.0f, c.duration(), 0.5f, edges,
                                          &count, &truncated}
                .run();
            if (count == 0) std::printf(" none");
            for (std::size_t e = 0; e < count; ++e)
                std::printf("%s %s %.6g s", e ? "," : "", edges[e].rising ? "rising" : "falling", double(edges[e].time));
            std::printf("%s\n", truncated ? ", and more" : "");
        }
    }

    std::printf("meshes %zu\n", model.meshes.size());
    for (std::size_t i = 0; i < model.meshes.size(); ++i) {
        const animation::SkinnedMesh& m = model.meshes[i];
        std::printf("  %zu '%s' node '%s': %zu vertices, %zu triangles, %zu joints used, max %d influences, "
                    "material %d\n",
                    i, m.name.c_str(), skeleton.name(std::size_t(m.node)).c_str(), m.vertex_count(),
                    m.triangle_count(), m.joints.size(), m.max_influences(), int(m.material));
    }

    std::printf("materials %zu\n", model.materials.size());
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
        const animation::Material& m = model.materials[i];
        std::printf("  %zu '%s' base color (%.3g, %.3g, %.3g, %.3g)", i, m.name.c_str(), double(m.base_color.r),
                    double(m.base_color.g), double(m.base_color.b), double(m.base_color.a));
        if (m.base_color_texture_written.empty())
            std::printf(", no texture\n");
        else if (m.embedded_texture >= 0)
            std::printf(", texture '%s' embedded #%d (%s)\n", m.base_color_texture_written.c_str(),
                        int(m.embedded_texture), model.textures[std::size_t(m.embedded_texture)].format.c_str());
        else if (m.base_color_texture_found)
            std::printf(", texture '%s' found at %s\n", m.base_color_texture_written.c_str(),
                        m.base_color_texture.c_str());
        else
            std::printf(", texture '%s' MISSING\n", m.base_color_texture_written.c_str());
    }
    std::printf("embedded textures %zu\n", model.textures.size());
    for (std::size_t i = 0; i < model.textures.size(); ++i) {
        const animation::EmbeddedTexture& t = model.textures[i];
        std::printf("  %zu '%s' %s, %zu bytes\n", i, t.name.c_str(), t.format.c_str(), t.bytes.size());
    }
    for (const std::string& w : model.warnings) std::printf("warning: %s\n", w.c_str());
    return 0;
}

}  // namespace sinew::viewer
