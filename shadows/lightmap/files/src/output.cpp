// The only file of sinew::lightmap that touches OpenImageIO.
#include <sinew/lightmap/output.hpp>

#include <sinew/animation/error.hpp>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <system_error>

namespace sinew::lightmap {

std::vector<std::uint8_t> preview_rgba8(const Lightmap& map, float exposure) {
    const std::size_t texels = std::size_t(map.width()) * std::size_t(map.height());
    std::vector<std::uint8_t> rgba(texels * 4);
    for (std::size_t i = 0; i < std::min(texels, map.light.size()); ++i) {
        for (int c = 0; c < 3; ++c)
            rgba[4 * i + std::size_t(c)] = std::uint8_t(std::lround(std::clamp(map.light[i][c] * exposure, 0.0f, 1.0f) * 255.0f));
        rgba[4 * i + 3] = 255;
    }
    return rgba;
}

namespace {

// R, G, B light, ambient occlusion, the first sun's visibility.
constexpr int channels = 5;

std::string hash_text(std::uint64_t hash) {
    char text[24];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
    return text;
}

// Writes to PATH.partial.EXT; the caller renames once every file is there.
std::filesystem::path write_partial(OIIO::ImageBuf& buffer, const std::filesystem::path& path) {
    auto temporary = path;
    temporary += ".partial" + path.extension().string();
    if (!buffer.write(temporary.string())) {
        std::error_code ec;
        std::filesystem::remove(temporary, ec);
        throw Error("lightmap: " + path.string() + ": " + buffer.geterror());
    }
    return temporary;
}

}  // namespace

void write_lightmap(const Lightmap& map, const std::filesystem::path& folder, const std::string& name,
                    std::uint64_t scene_hash, float exposure) {
    if (name.empty()) throw Error("lightmap: " + folder.string() + ": no file name to write the lightmap as");
    const std::size_t texels = std::size_t(map.width()) * std::size_t(map.height());
    if (map.light.empty()) throw Error("lightmap: " + (folder / name).string() + ": nothing to write (empty lightmap)");
    if (map.light.size() != texels || map.ao.size() != texels || map.sun_visibility.size() != texels)
        throw Error("lightmap: " + (folder / name).string() + ": its light, AO and sun channels are not " +
                    std::to_string(map.width()) + "x" + std::to_string(map.height()) + " each");
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) throw Error("lightmap: cannot create " + folder.string() + " (" + ec.message() + ")");
    {
        // Fails here, before any image is encoded, when the folder is read-only.
        const auto probe = folder / ".sinew-write-test";
        std::ofstream out(probe);
        if (!out) throw Error("lightmap: cannot write to " + folder.string());
        out.close();
        std::filesystem::remove(probe, ec);
    }
    const auto exr = folder / (name + ".exr"), png = folder / (name + ".png");

    OIIO::ImageSpec hdr(map.width(), map.height(), channels, OIIO::TypeDesc::FLOAT);
    hdr.channelnames = {"R", "G", "B", "AO", "SunVisibility"};
    hdr.alpha_channel = -1;
    hdr.attribute("sinew:scene_hash", hash_text(scene_hash));
    hdr.attribute("compression", "zip");
    OIIO::ImageBuf hdr_buffer(hdr);
    std::vector<float> pixels(map.light.size() * channels);
    for (std::size_t i = 0; i < map.light.size(); ++i) {
        float* p = pixels.data() + channels * i;
        p[0] = map.light[i].r;
        p[1] = map.light[i].g;
        p[2] = map.light[i].b;
        p[3] = map.ao[i];
        p[4] = map.sun_visibility[i];
    }
    hdr_buffer.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, pixels.data());

    OIIO::ImageSpec ldr(map.width(), map.height(), 4, OIIO::TypeDesc::UINT8);
    OIIO::ImageBuf ldr_buffer(ldr);
    const auto preview = preview_rgba8(map, exposure);
    ldr_buffer.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, preview.data());

    const auto exr_partial = write_partial(hdr_buffer, exr);
    std::filesystem::path png_partial;
    try {
        png_partial = write_partial(ldr_buffer, png);
    } catch (...) {
        std::filesystem::remove(exr_partial, ec);
        throw;
    }
    std::filesystem::rename(exr_partial, exr, ec);
    if (!ec) std::filesystem::rename(png_partial, png, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(exr_partial, ignored);
        std::filesystem::remove(png_partial, ignored);
        std::filesystem::remove(exr, ignored);
        throw Error("lightmap: " + folder.string() + ": " + ec.message());
    }
}

bool read_cached_lightmap(Lightmap& map, const std::filesystem::path& exr, std::uint64_t scene_hash) {
    std::error_code ec;
    if (!std::filesystem::exists(exr, ec)) return false;
    auto input = OIIO::ImageInput::open(exr.string());
    if (!input) return false;
    const OIIO::ImageSpec& spec = input->spec();
    if (spec.width != map.width() || spec.height != map.height() || spec.nchannels != channels ||
        spec.get_string_attribute("sinew:scene_hash") != hash_text(scene_hash))
        return false;
    std::vector<float> pixels(std::size_t(spec.width) * std::size_t(spec.height) * channels);
    if (!input->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data())) return false;
    const std::size_t n = pixels.size() / channels;
    map.light.resize(n);
    map.ao.resize(n);
    map.sun_visibility.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = pixels.data() + channels * i;
        map.light[i] = {p[0], p[1], p[2]};
        map.ao[i] = p[3];
        map.sun_visibility[i] = p[4];
    }
    return true;
}

}  // namespace sinew::lightmap
