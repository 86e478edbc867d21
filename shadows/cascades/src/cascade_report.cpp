#include <sinew/raster/raster.hpp>
#include <sinew/shadows/cascade_colors.hpp>
#include <sinew/shadows/cascade_report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace sinew::shadows {

namespace {

void append_number(std::string& out, double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.9g", v);
    out += text;
}

void append_format(std::string& out, const char* format, auto... values) {
    char text[256];
    std::snprintf(text, sizeof text, format, values...);
    out += text;
}

raster::Color to_color(glm::vec3 c, float scale = 1.0f) {
    auto channel = [&](float v) { return std::uint8_t(std::clamp(v * scale, 0.0f, 1.0f) * 255.0f + 0.5f); };
    return {channel(c.r), channel(c.g), channel(c.b), 255};
}

}  // namespace

std::string cascades_json(const CascadeSet& set) {
    std::string out = "{\"splits\": [";
    for (int i = 0; i <= set.count && set.count > 0; ++i) {
        if (i) out += ", ";
        append_number(out, set.splits[std::size_t(i)]);
    }
    out += "], \"cascades\": [";
    for (int i = 0; i < set.count; ++i) {
        const Cascade& c = set.cascades[std::size_t(i)];
        if (i) out += ", ";
        out += "{\"near\": ";
        append_number(out, c.near);
        out += ", \"far\": ";
        append_number(out, c.far);
        out += ", \"texel_world_size\": ";
        append_number(out, c.texel_world_size);
        out += ", \"light_view_proj\": [";
        for (int k = 0; k < 16; ++k) {
            if (k) out += ", ";
            append_number(out, c.light_view_proj[k / 4][k % 4]);
        }
        out += "]}";
    }
    out += "]}\n";
    return out;
}

std::string cascades_text(const CascadeSet& set) {
    std::string out = "splits:";
    for (int i = 0; i <= set.count && set.count > 0; ++i) append_format(out, " %.6g", double(set.splits[std::size_t(i)]));
    out += "\n";
    for (int i = 0; i < set.count; ++i) {
        const Cascade& c = set.cascades[std::size_t(i)];
        append_format(out, "cascade %d: depth %.6g .. %.6g (fitted from %.6g), texel %.6g world units, sphere radius %.6g\n",
                      i, double(c.near), double(c.far), double(c.fit_near), double(c.texel_world_size),
                      double(c.sphere_radius));
        out += "  light_view_proj (rows):\n";
        for (int r = 0; r < 4; ++r)
            append_format(out, "    %12.6g %12.6g %12.6g %12.6g\n", double(c.light_view_proj[0][r]),
                          double(c.light_view_proj[1][r]), double(c.light_view_proj[2][r]),
                          double(c.light_view_proj[3][r]));
    }
    return out;
}

raster::Image cascade_diagram(const CascadeSet& set, const CascadeCamera& camera, int width, int height) {
    raster::Image image(width, height);
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        image.rgba[i] = 24, image.rgba[i + 1] = 24, image.rgba[i + 2] = 28, image.rgba[i + 3] = 255;
    }
    if (set.count <= 0 || width < 8 || height < 8) return image;

    const auto frustum = frustum_slice_corners(camera, set.splits[0], set.splits[std::size_t(set.count)]);
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    auto grow = [&](glm::vec3 p) {
        lo = glm::min(lo, glm::vec2(p.x, p.z));
        hi = glm::max(hi, glm::vec2(p.x, p.z));
    };
    for (const glm::vec3& p : frustum) grow(p);
    grow(glm::vec3(glm::inverse(camera.view)[3]));
    for (int i = 0; i < set.count; ++i)
        for (const glm::vec3& p : light_box_corners(set.cascades[std::size_t(i)])) grow(p);

    const float margin = 12.0f;
    const glm::vec2 extent = glm::max(hi - lo, glm::vec2(1e-6f));
    const float scale = std::min((float(width) - 2 * margin) / extent.x, (float(height) - 2 * margin) / extent.y);
    const glm::vec2 offset = (glm::vec2(width, height) - extent * scale) * 0.5f;
    auto to_pixel = [&](glm::vec3 p) {
        return glm::ivec2(int(std::floor(offset.x + (p.x - lo.x) * scale)), int(std::floor(offset.y + (p.z - lo.y) * scale)));
    };
    const glm::ivec2 size(width, height);
    auto line = [&](glm::vec3 a, glm::vec3 b, raster::Color color) {
        raster::for_each_line_pixel(to_pixel(a), to_pixel(b), size,
                                    [&](int x, int y) { raster::set_pixel(image, x, y, color); });
    };
    // Edges of a box whose corner index bits are x, y, z.
    auto box_edges = [&](const std::array<glm::vec3, 8>& c, raster::Color color) {
        for (int i = 0; i < 8; ++i)
            for (int bit = 1; bit < 8; bit <<= 1)
                if (!(i & bit)) line(c[std::size_t(i)], c[std::size_t(i | bit)], color);
    };

    for (int i = 0; i < set.count; ++i)
        box_edges(light_box_corners(set.cascades[std::size_t(i)]), to_color(cascade_colors[std::size_t(i)], 0.75f));

    // Split planes: the 4 corners at each split depth (projected to XZ, a segment or a quad).
    for (int i = 0; i <= set.count; ++i) {
        const auto c = frustum_slice_corners(camera, set.splits[std::size_t(i)], set.splits[std::size_t(i)]);
        const raster::Color color = i == 0 || i == set.count ? raster::Color{230, 230, 230, 255}
                                                            : to_color(cascade_colors[std::size_t(i - 1)]);
        for (int k = 0; k < 4; ++k) line(c[std::size_t(k)], c[std::size_t((k + 1) % 4)], color);
    }
    // The frustum's side edges, from the camera position through the far corners.
    const glm::vec3 eye = glm::vec3(glm::inverse(camera.view)[3]);
    for (int k = 4; k < 8; ++k) line(eye, frustum[std::size_t(k)], {230, 230, 230, 255});
    return image;
}

}  // namespace sinew::shadows
