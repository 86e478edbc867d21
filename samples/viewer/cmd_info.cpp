// sinew info MODEL: what the importer makes of a file (joints, clips, meshes, materials).
#include "commands.hpp"
#include "model_file.hpp"

#include <sinew/import/load.hpp>

#include <cstdio>
#include <string>

namespace sinew::viewer {

int info_command(cli::Args& args) {
    const auto max_palette = args.value("--max-palette");
    auto path = args.positional();
    args.finish();
    if (!path) throw Error("needs a model file: sinew info MODEL");
    import::Options options;
    if (max_palette) options.max_palette_joints = std::size_t(cli::parse_int("--max-palette", *max_palette, 2, 65535));
    const animation::Model model = load_model_file(*path, options);
    const animation::Skeleton& skeleton = model.skeleton;

    std::printf("model %s\n", path->c_str());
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
