#include <sinew/lightmap/atlas.hpp>

#include <sinew/animation/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <vector>

namespace sinew::lightmap {

glm::vec3 Chart::point(float s, float t) const {
    const float u = plane_min.x + s / float(width) * plane_size.x;
    const float v = plane_min.y + t / float(height) * plane_size.y;
    return normal * plane_offset + axis_u * u + axis_v * v;
}

glm::vec2 Chart::texel_coordinates(glm::vec3 p) const {
    return {(glm::dot(p, axis_u) - plane_min.x) / plane_size.x * float(width),
            (glm::dot(p, axis_v) - plane_min.y) / plane_size.y * float(height)};
}

namespace {

// In-plane axes following the world axes the plane is closest to, so axis-aligned faces get
// tight rectangles.
void plane_axes(glm::vec3 n, glm::vec3& u, glm::vec3& v) {
    const glm::vec3 a = glm::abs(n);
    glm::vec3 reference(0.0f);
    if (a.x <= a.y && a.x <= a.z) reference.x = 1.0f;
    else if (a.y <= a.z) reference.y = 1.0f;
    else reference.z = 1.0f;
    u = glm::normalize(reference - n * glm::dot(reference, n));
    v = glm::cross(n, u);
}

int texels_along(float extent, float density) {
    // A hair below the product, so 1.0 unit at 8 texels is 8 texels and not 9 from rounding.
    // Held within int before the conversion (1e30 texels a unit wrapped to a small chart); the
    // caller refuses anything past its max_size.
    return int(std::clamp(std::ceil(double(extent) * double(density) - 1e-4), 1.0, double(std::numeric_limits<int>::max())));
}

// Normal cells a side: the largest change of a component between normals that still match
// (dot > 1 - 1e-5) is under 0.0045.
constexpr float normal_cell = 0.01f;

struct Cell {
    int nx, ny, nz;
    std::int64_t d;
    bool operator==(const Cell&) const = default;
};
struct CellHash {
    std::size_t operator()(const Cell& c) const {
        std::uint64_t h = 1469598103934665603ull;
        for (const std::uint64_t v : {std::uint64_t(std::uint32_t(c.nx)), std::uint64_t(std::uint32_t(c.ny)),
                                      std::uint64_t(std::uint32_t(c.nz)), std::uint64_t(c.d)})
            h = (h ^ v) * 1099511628211ull;
        return std::size_t(h);
    }
};

}  // namespace

float texel_density_for(const Scene& scene, double texels) {
    validate(scene);
    if (!(texels > 0.0) || !std::isfinite(texels)) throw Error("lightmap: a texel budget must be a finite number > 0");
    double area = 0.0;
    for (const Mesh& mesh : scene.meshes) {
        if (!mesh.receives) continue;
        for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            const glm::dvec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                             c = mesh.positions[mesh.indices[t + 2]];
            area += 0.5 * glm::length(glm::cross(b - a, c - a));
        }
    }
    // validate() has refused degenerate triangles and scenes without a receiver.
    const float density = float(std::sqrt(texels / area));
    if (!std::isfinite(density) || !(density > 0.0f))
        throw Error("lightmap: a budget of " + std::to_string(texels) + " texels gives no usable texel density for this scene");
    return density;
}

Atlas build_atlas(const Scene& scene, const AtlasSettings& settings) {
    if (!std::isfinite(settings.texels_per_unit) || !(settings.texels_per_unit > 0.0f)) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", double(settings.texels_per_unit));
        throw Error(std::string("lightmap: texel density '") + text + "' is not a finite positive number of texels per unit");
    }
    if (settings.gutter < 2) throw Error("lightmap: a gutter of " + std::to_string(settings.gutter) + " texels is under the 2 bilinear filtering needs");
    // Bounded so that every sum of the packer stays within int.
    if (settings.gutter > 64) throw Error("lightmap: a gutter of " + std::to_string(settings.gutter) + " texels is over 64");
    if (settings.max_size < 1 || settings.max_size > 16384)
        throw Error("lightmap: an atlas side limit of " + std::to_string(settings.max_size) + " is outside 1..16384");
    validate(scene);

    Atlas atlas;
    atlas.settings = settings;
    atlas.triangle_chart.resize(scene.meshes.size());
    atlas.corner_uvs.resize(scene.meshes.size());
    for (std::uint32_t m = 0; m < scene.meshes.size(); ++m) {
        const Mesh& mesh = scene.meshes[m];
        if (!mesh.receives) continue;
        const std::size_t first_chart = atlas.charts.size();
        const std::size_t count = mesh.indices.size() / 3;
        atlas.triangle_chart[m].resize(count);
        glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-lo);
        for (const auto& p : mesh.positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        const float tolerance = 1e-5f * std::max(1.0f, glm::length(hi - lo));
        // A triangle joins the first chart made (of this mesh) whose plane it lies in. Charts are
        // found through cells of their normal and offset, larger than what still matches (a
        // normal within 0.0045 rad moves each component less than a normal cell, an offset
        // within the tolerance less than an offset cell), so the 3 x 3 x 3 x 3 cells around a
        // triangle's hold every chart that can match: a mesh of many planes is not quadratic.
        const auto cell = [&](glm::vec3 n, float d) {
            const glm::ivec3 nc(glm::floor(n / normal_cell));
            const double dc = std::clamp(std::floor(double(d) / (4.0 * double(tolerance))), -0x1p62, 0x1p62);
            return Cell{nc.x, nc.y, nc.z, std::int64_t(dc)};
        };
        std::unordered_map<Cell, std::vector<std::uint32_t>, CellHash> charts_in;
        for (std::uint32_t t = 0; t < count; ++t) {
            const glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                            c = mesh.positions[mesh.indices[3 * t + 2]];
            const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
            const float d = glm::dot(n, a);
            std::size_t chart = atlas.charts.size();
            const Cell home = cell(n, d);
            for (int i = 0; i < 81; ++i) {
                const Cell near{home.nx + i % 3 - 1, home.ny + i / 3 % 3 - 1, home.nz + i / 9 % 3 - 1, home.d + i / 27 - 1};
                const auto found = charts_in.find(near);
                if (found == charts_in.end()) continue;
                for (const std::uint32_t k : found->second)
                    if (k < chart && glm::dot(atlas.charts[k].normal, n) > 1.0f - 1e-5f &&
                        std::fabs(atlas.charts[k].plane_offset - d) <= tolerance) {
                        chart = k;
                        break;  // each cell's list is in the order the charts were made
                    }
            }
            if (chart == atlas.charts.size()) {
                charts_in[home].push_back(std::uint32_t(chart));
                Chart fresh;
                fresh.mesh = m;
                fresh.normal = n;
                fresh.plane_offset = d;
                plane_axes(n, fresh.axis_u, fresh.axis_v);
                atlas.charts.push_back(std::move(fresh));
            }
            atlas.charts[chart].triangles.push_back(t);
            atlas.triangle_chart[m][t] = std::uint32_t(chart);
        }
        for (std::size_t chart = first_chart; chart < atlas.charts.size(); ++chart) {
            Chart& c = atlas.charts[chart];
            glm::vec2 cmin(std::numeric_limits<float>::infinity()), cmax(-cmin);
            for (const std::uint32_t t : c.triangles)
                for (int k = 0; k < 3; ++k) {
                    const glm::vec3 p = mesh.positions[mesh.indices[3 * t + std::uint32_t(k)]];
                    const glm::vec2 q(glm::dot(p, c.axis_u), glm::dot(p, c.axis_v));
                    cmin = glm::min(cmin, q);
                    cmax = glm::max(cmax, q);
                }
            c.plane_min = cmin;
            c.plane_size = cmax - cmin;
            // Lying down: shelves pack wide charts better (the demo's long ground halves the atlas).
            if (c.plane_size.y > c.plane_size.x) {
                std::swap(c.axis_u, c.axis_v);
                std::swap(c.plane_min.x, c.plane_min.y);
                std::swap(c.plane_size.x, c.plane_size.y);
            }
            c.width = texels_along(c.plane_size.x, settings.texels_per_unit);
            c.height = texels_along(c.plane_size.y, settings.texels_per_unit);
            if (c.width > settings.max_size || c.height > settings.max_size)
                throw Error("lightmap: mesh '" + mesh.name + "' needs a chart of " + std::to_string(c.width) + "x" +
                            std::to_string(c.height) + " texels, past the " + std::to_string(settings.max_size) +
                            " limit; lower the texel density");
        }
    }

    // Shelf packing, tallest first (ties by size, then by order, so the layout is fixed).
    const int g = settings.gutter;
    std::vector<std::size_t> order(atlas.charts.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const Chart &ca = atlas.charts[a], &cb = atlas.charts[b];
        if (ca.height != cb.height) return ca.height > cb.height;
        return ca.width > cb.width;
    });
    double area = 0.0;
    int widest = 0;
    for (const auto& c : atlas.charts) {
        area += double(c.width + 2 * g) * double(c.height + 2 * g);
        widest = std::max(widest, c.width + 2 * g);
    }
    int width = std::max(widest, int(std::ceil(std::sqrt(area) * 1.15)));
    width = (width + 3) / 4 * 4;
    int x = 0, y = 0, shelf = 0;
    for (const std::size_t i : order) {
        Chart& c = atlas.charts[i];
        const int w = c.width + 2 * g, h = c.height + 2 * g;
        if (x + w > width) {
            y += shelf;
            x = 0;
            shelf = 0;
        }
        c.x = x + g;
        c.y = y + g;
        x += w;
        shelf = std::max(shelf, h);
    }
    atlas.width = width;
    atlas.height = (y + shelf + 3) / 4 * 4;
    if (atlas.width > settings.max_size || atlas.height > settings.max_size)
        throw Error("lightmap: the atlas would be " + std::to_string(atlas.width) + "x" + std::to_string(atlas.height) +
                    " texels, past the " + std::to_string(settings.max_size) + " limit; lower the texel density");

    for (std::uint32_t m = 0; m < scene.meshes.size(); ++m) {
        const Mesh& mesh = scene.meshes[m];
        if (!mesh.receives) continue;
        auto& uvs = atlas.corner_uvs[m];
        uvs.resize(mesh.indices.size());
        for (std::size_t k = 0; k < mesh.indices.size(); ++k) {
            const Chart& c = atlas.charts[atlas.triangle_chart[m][k / 3]];
            const glm::vec2 st = c.texel_coordinates(mesh.positions[mesh.indices[k]]);
            uvs[k] = {(float(c.x) + st.x) / float(atlas.width), (float(c.y) + st.y) / float(atlas.height)};
        }
    }
    return atlas;
}

}  // namespace sinew::lightmap
