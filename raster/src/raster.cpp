#include <sinew/animation/error.hpp>
#include <sinew/raster/raster.hpp>

#include <cmath>
#include <cstring>
#include <string>

namespace sinew::raster {

using detail::ProjectedVertex;
using detail::WindowVertex;

Color get_pixel(const Image& image, int x, int y) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return {0, 0, 0, 0};
    const std::uint8_t* p = image.pixel(x, y);
    return {p[0], p[1], p[2], p[3]};
}

void set_pixel(Image& image, int x, int y, Color color) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
    std::uint8_t* p = image.pixel(x, y);
    p[0] = color.r, p[1] = color.g, p[2] = color.b, p[3] = color.a;
}

void draw_line(Image& image, glm::ivec2 a, glm::ivec2 b, Color color) {
    for_each_line_pixel(a, b, glm::ivec2(image.width, image.height),
                        [&](int x, int y) { std::memcpy(image.pixel(x, y), &color, 4); });
}

void fill_triangle_sweep(Image& image, glm::ivec2 t0, glm::ivec2 t1, glm::ivec2 t2, Color color) {
    for_each_sweep_pixel(t0, t1, t2, glm::ivec2(image.width, image.height),
                         [&](int x, int y) { std::memcpy(image.pixel(x, y), &color, 4); });
}

RasterTarget::RasterTarget(int width, int height)
    : color(width, height), depth(std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0)), 1.0f) {}

void RasterTarget::clear(Color background, float far_depth) {
    std::uint32_t packed;
    std::memcpy(&packed, &background, 4);
    auto* pixels = reinterpret_cast<std::uint32_t*>(color.rgba.data());
    std::fill(pixels, pixels + color.rgba.size() / 4, packed);
    depth.assign(std::size_t(width()) * std::size_t(height()), far_depth);
}

namespace {

static_assert(sizeof(Color) == 4);

// ---- Clip space ----------------------------------------------------------------------------
constexpr float min_w = 1e-5f;

// Reject bits: outside one frustum plane (all three outside the same one: nothing to draw).
enum : std::uint32_t { left = 1, right = 2, bottom = 4, top = 8, near_plane = 16, far_plane = 32 };
// Clip bits: planes the clipper must apply before the divide.
enum : std::uint32_t {
    clip_w = 1, clip_near = 2, clip_far = 4, clip_gx0 = 8, clip_gx1 = 16, clip_gy0 = 32, clip_gy1 = 64,
    not_finite = 128  // not a plane: a vertex with a NaN or infinite coordinate, whose triangle is dropped
};
constexpr int clip_planes = 7;

// The guard band keeps window coordinates within about +-16k pixels, so 1/256-pixel snapped
// coordinates fit 32 bits and edge products 64 bits; only triangles beyond it are clipped in x/y.
// At least the viewport itself (1), for targets wider than 16384.
float guard_band(int width, int height) { return std::max(1.0f, 16384.0f / float(std::max({width, height, 1}))); }

inline std::uint32_t reject_bits(const glm::vec4& p) {
    return (p.x < -p.w ? left : 0u) | (p.x > p.w ? right : 0u) | (p.y < -p.w ? bottom : 0u) |
           (p.y > p.w ? top : 0u) | (p.z < -p.w ? near_plane : 0u) | (p.z > p.w ? far_plane : 0u);
}

inline std::uint32_t clip_bits(const glm::vec4& p, float guard) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.w)) return not_finite;
    const float g = guard * p.w;
    return (p.w < min_w ? clip_w : 0u) | (p.z < -p.w ? clip_near : 0u) | (p.z > p.w ? clip_far : 0u) |
           (p.x < -g ? clip_gx0 : 0u) | (p.x > g ? clip_gx1 : 0u) | (p.y < -g ? clip_gy0 : 0u) |
           (p.y > g ? clip_gy1 : 0u);
}

// In double: with a vertex far out (1e12 in clip space) a float sum loses the guard band's
// few hundred units, and the clipped edge lands in the wrong place.
double plane_distance(int plane, const glm::vec4& v, float guard_band) {
    const glm::dvec4 p(v);
    const double guard = guard_band;
    switch (plane) {
        case 0: return p.w - double(min_w);
        case 1: return p.z + p.w;
        case 2: return p.w - p.z;
        case 3: return p.x + guard * p.w;
        case 4: return guard * p.w - p.x;
        case 5: return p.y + guard * p.w;
        default: return guard * p.w - p.y;
    }
}

struct ClipVertexInternal {
    glm::vec4 position;
    glm::vec4 attributes;
};
constexpr int max_polygon = 3 + clip_planes;

// Sutherland-Hodgman against the planes in the mask; returns the vertex count (0: gone).
// New vertices are always interpolated from the inside end, so two triangles sharing a clipped
// edge get bit-identical points there.
int clip_polygon(ClipVertexInternal* poly, int count, std::uint32_t planes, float guard) {
    ClipVertexInternal buffer[max_polygon];
    for (int plane = 0; plane < clip_planes && count > 0; ++plane) {
        if (!(planes & (1u << plane))) continue;
        int out = 0;
        for (int i = 0; i < count; ++i) {
            const ClipVertexInternal& cur = poly[i];
            const ClipVertexInternal& prev = poly[(i + count - 1) % count];
            const double dc = plane_distance(plane, cur.position, guard);
            const double dp = plane_distance(plane, prev.position, guard);
            // In double too: the differences of finite clip coordinates near the float limit
            // (3e38) are past it, and 0 * inf would make the new vertex NaN.
            auto cross = [&](const ClipVertexInternal& in, double din, const ClipVertexInternal& outside, double dout) {
                const double t = din / (din - dout);
                const auto lerp = [t](const glm::vec4& a, const glm::vec4& b) {
                    return glm::vec4(glm::dvec4(a) + t * (glm::dvec4(b) - glm::dvec4(a)));
                };
                buffer[out++] = {lerp(in.position, outside.position), lerp(in.attributes, outside.attributes)};
            };
            if (dc >= 0) {
                if (dp < 0) cross(cur, dc, prev, dp);
                buffer[out++] = cur;
            } else if (dp >= 0) {
                cross(prev, dp, cur, dc);
            }
        }
        count = out;
        std::copy(buffer, buffer + count, poly);
    }
    return count;
}

// Spelled out: glm's operator* is not inlined at -O2 and showed in the profile.
inline glm::vec4 transform(const glm::mat4& m, const glm::vec3& p) {
    glm::vec4 r;
    for (int row = 0; row < 4; ++row) r[row] = m[0][row] * p.x + m[1][row] * p.y + m[2][row] * p.z + m[3][row];
    return r;
}

inline WindowVertex to_window(const glm::vec4& clip, const glm::vec4& attributes, float width, float height) {
    WindowVertex v;
    v.inv_w = 1.0f / clip.w;
    v.x = (clip.x * v.inv_w * 0.5f + 0.5f) * width;
    v.y = (0.5f - clip.y * v.inv_w * 0.5f) * height;
    v.depth = clip.z * v.inv_w * 0.5f + 0.5f;
    v.fx = std::int32_t(detail::snap(v.x));
    v.fy = std::int32_t(detail::snap(v.y));
    v.attributes = attributes;
    return v;
}

// ---- Triangle setup --------------------------------------------------------------------------
// A value linear in window space: value at the centre of pixel (ox, oy) plus slopes.
struct Plane {
    float at_origin = 0, dx = 0, dy = 0;
    float at(float rx, float ry) const { return at_origin + dx * rx + dy * ry; }
};

struct Prepared {
    detail::EdgeSetup edges;
    glm::ivec2 pixel[3];  // for the line sweep
    Plane depth;
    Plane inv_w;              // perspective: attributes = attribute_over_w / inv_w
    Plane attribute_over_w[4];
};

struct Context {
    glm::ivec2 size;
    bool cull_back_faces;
    FillMethod fill;
    int attribute_count;  // interpolated perspective-correctly; 0 skips the 1/w planes
};

inline float attribute(const WindowVertex& v, int i) { return v.attributes[i]; }
inline float attribute(const ProjectedVertex& v, int) { return v.shade; }

// Degenerate, culled and off-screen triangles return false. Front faces are CCW in NDC, which
// is negative area in window coordinates (y down).
template <class Vertex>
[[gnu::always_inline]] inline bool prepare(const Context& ctx, const Vertex& a, const Vertex& b, const Vertex& c, Prepared& p) {
    if (!detail::setup_triangle(a.fx, a.fy, b.fx, b.fy, c.fx, c.fy, ctx.size, p.edges, ctx.cull_back_faces)) return false;
    constexpr float to_pixels = 1.0f / float(detail::subpixel_one);
    const float x0 = float(a.fx) * to_pixels, y0 = float(a.fy) * to_pixels;
    const float dx1 = float(b.fx - a.fx) * to_pixels, dy1 = float(b.fy - a.fy) * to_pixels;
    const float dx2 = float(c.fx - a.fx) * to_pixels, dy2 = float(c.fy - a.fy) * to_pixels;
    const float inv_area = float(double(detail::subpixel_one * detail::subpixel_one) / double(p.edges.area));
    const float rx = float(p.edges.x0) + 0.5f - x0, ry = float(p.edges.y0) + 0.5f - y0;
    auto plane = [&](float v0, float v1, float v2) {
        Plane q;
        q.dx = ((v1 - v0) * dy2 - (v2 - v0) * dy1) * inv_area;
        q.dy = (dx1 * (v2 - v0) - dx2 * (v1 - v0)) * inv_area;
        q.at_origin = v0 + q.dx * rx + q.dy * ry;
        return q;
    };
    p.depth = plane(a.depth, b.depth, c.depth);
    if (ctx.attribute_count > 0) {
        p.inv_w = plane(a.inv_w, b.inv_w, c.inv_w);
        for (int i = 0; i < ctx.attribute_count; ++i)
            p.attribute_over_w[i] = plane(attribute(a, i) * a.inv_w, attribute(b, i) * b.inv_w, attribute(c, i) * c.inv_w);
    }
    if (ctx.fill == FillMethod::line_sweep) {
        p.pixel[0] = {a.fx >> detail::subpixel_bits, a.fy >> detail::subpixel_bits};
        p.pixel[1] = {b.fx >> detail::subpixel_bits, b.fy >> detail::subpixel_bits};
        p.pixel[2] = {c.fx >> detail::subpixel_bits, c.fy >> detail::subpixel_bits};
    }
    return true;
}

// span(y, first_x, last_x, rx, ry): rx, ry of first_x relative to the planes' origin.
template <class Span>
void walk(const Context& ctx, const Prepared& p, Span&& span) {
    const int ox = p.edges.x0, oy = p.edges.y0;
    auto row = [&](int y, int first, int last) { span(y, first, last, float(first - ox), float(y - oy)); };
    if (ctx.fill == FillMethod::edge_function)
        detail::walk_triangle_spans(p.edges, row);
    else
        detail::sweep_spans(p.pixel[0], p.pixel[1], p.pixel[2], ctx.size, row);
}

// Clips a triangle and calls each(const WindowVertex&, ...) for the triangles of the fan.
template <class Each>
void clip_and_fan(const ClipVertexInternal (&in)[3], std::uint32_t planes, float guard, glm::ivec2 size, Each&& each) {
    ClipVertexInternal poly[max_polygon] = {in[0], in[1], in[2]};
    const int count = clip_polygon(poly, 3, planes, guard);
    if (count < 3) return;
    WindowVertex window[max_polygon];
    for (int i = 0; i < count; ++i)
        window[i] = to_window(poly[i].position, poly[i].attributes, float(size.x), float(size.y));
    for (int i = 1; i + 1 < count; ++i) each(window[0], window[i], window[i + 1]);
}

std::uint32_t pack(Color c) {
    std::uint32_t v;
    std::memcpy(&v, &c, 4);
    return v;
}

Color scaled(Color base, float intensity) {
    auto channel = [&](std::uint8_t v) { return std::uint8_t(std::clamp(float(v) * intensity + 0.5f, 0.0f, 255.0f)); };
    return {channel(base.r), channel(base.g), channel(base.b), base.a};
}

// Wireframe: each edge clipped as a segment (so clip planes add no fake edges), then drawn.
std::size_t draw_clipped_segment(Image& image, glm::vec4 a, glm::vec4 b, std::uint32_t planes, float guard, Color color) {
    for (int plane = 0; plane < clip_planes; ++plane) {
        if (!(planes & (1u << plane))) continue;
        const double da = plane_distance(plane, a, guard), db = plane_distance(plane, b, guard);
        if (da < 0 && db < 0) return 0;
        if (da < 0) a = glm::vec4(glm::dvec4(b) + (db / (db - da)) * (glm::dvec4(a) - glm::dvec4(b)));
        if (db < 0) b = glm::vec4(glm::dvec4(a) + (da / (da - db)) * (glm::dvec4(b) - glm::dvec4(a)));
    }
    const WindowVertex wa = to_window(a, {}, float(image.width), float(image.height));
    const WindowVertex wb = to_window(b, {}, float(image.width), float(image.height));
    std::size_t pixels = 0;
    for_each_line_pixel({wa.fx >> detail::subpixel_bits, wa.fy >> detail::subpixel_bits},
                        {wb.fx >> detail::subpixel_bits, wb.fy >> detail::subpixel_bits}, {image.width, image.height},
                        [&](int x, int y) {
                            std::memcpy(image.pixel(x, y), &color, 4);
                            ++pixels;
                        });
    return pixels;
}

}  // namespace

RasterStats render_mesh(RasterTarget& target, const RasterMesh& mesh, const glm::mat4& view_projection,
                        const glm::mat4& model, const RasterOptions& options) {
    RasterStats stats;
    const std::size_t vertex_count = mesh.positions.size();
    if (mesh.indices.size() % 3 != 0)
        throw Error("render_mesh(): " + std::to_string(mesh.indices.size()) + " indices, not a multiple of 3");
    for (std::uint32_t index : mesh.indices)
        if (index >= vertex_count)
            throw Error("render_mesh(): index " + std::to_string(index) + " out of range (" +
                        std::to_string(vertex_count) + " positions)");
    if (options.mode == ShadeMode::gouraud && mesh.normals.size() != vertex_count)
        throw Error("render_mesh(): gouraud needs one normal per position (" + std::to_string(mesh.normals.size()) +
                    " normals, " + std::to_string(vertex_count) + " positions)");
    if (target.width() <= 0 || target.height() <= 0) return stats;
    if (target.depth.size() != std::size_t(target.width()) * std::size_t(target.height()))
        target.depth.assign(std::size_t(target.width()) * std::size_t(target.height()), 1.0f);

    const int width = target.width(), height = target.height();
    const float guard = guard_band(width, height);
    const glm::vec3 light = glm::normalize(options.light_direction);
    const float ambient = std::clamp(options.ambient, 0.0f, 1.0f);
    const bool gouraud = options.mode == ShadeMode::gouraud;

    // Vertex stage, once per vertex.
    const glm::mat4 mvp = view_projection * model;
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(model)));
    // cross(M a, M b) = det(M) M^-T cross(a, b): the world-space face normal from model-space
    // edges, keeping the sign a mirroring model gives it.
    const glm::mat3 face_normal_matrix = glm::determinant(glm::mat3(model)) < 0 ? -normal_matrix : normal_matrix;
    std::vector<ProjectedVertex>& vertices = target.scratch;
    vertices.resize(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) {
        ProjectedVertex& v = vertices[i];
        const glm::vec4 clip = transform(mvp, mesh.positions[i]);
        v.reject_bits = reject_bits(clip);
        v.clip_bits = clip_bits(clip, guard);
        v.shade = 0;
        if (gouraud) {
            const float diffuse = std::max(0.0f, glm::dot(glm::normalize(normal_matrix * mesh.normals[i]), light));
            v.shade = ambient + (1.0f - ambient) * diffuse;
        }
        if (v.clip_bits == 0) {
            const WindowVertex w = to_window(clip, {}, float(width), float(height));
            v.fx = w.fx, v.fy = w.fy, v.depth = w.depth, v.inv_w = w.inv_w;
        }
    }
    auto clip_position = [&](std::uint32_t i) { return transform(mvp, mesh.positions[i]); };

    const Context ctx{{width, height}, options.cull_back_faces, options.fill, gouraud ? 1 : 0};
    auto* color = reinterpret_cast<std::uint32_t*>(target.color.rgba.data());
    float* depth = target.depth.data();
    const std::uint32_t base = pack(options.base);
    const bool depth_test = options.depth_test;
    Prepared prepared;
    std::size_t pixels = 0;

    // The handbook takes cross(v2 - v0, v1 - v0), the inward normal of a CCW face, with the light
    // at (0, 0, -1), and skips faces whose intensity is <= 0: that culls back faces only while
    // the light comes from the eye. Here the normal is outward, back faces are culled by their
    // window winding, and faces turned from the light are drawn dark (they still hide others).
    auto flat_color = [&](std::uint32_t i0, std::uint32_t i1, std::uint32_t i2) {
        const glm::vec3 p0 = mesh.positions[i0];
        const glm::vec3 n = face_normal_matrix * glm::cross(mesh.positions[i1] - p0, mesh.positions[i2] - p0);
        const float length = glm::length(n);
        const float diffuse = length > 0 ? std::max(0.0f, glm::dot(n, light) / length) : 0.0f;
        return pack(scaled(options.base, ambient + (1.0f - ambient) * diffuse));
    };
    // Shades the prepared triangle. Everything the pixel loop reads is copied to locals first:
    // stores into the float depth buffer may otherwise alias the float planes.
    auto shade = [&](std::uint32_t flat) {
        const Plane z_plane = prepared.depth;
        const std::size_t stride = std::size_t(width);
        float* const depth_out = depth;
        std::uint32_t* const color_out = color;
        std::size_t written = 0;
        switch (options.mode) {
            case ShadeMode::flat:
                walk(ctx, prepared, [=, &written](int y, int first, int last, float rx, float ry) {
                    float* d = depth_out + std::size_t(y) * stride;
                    std::uint32_t* c = color_out + std::size_t(y) * stride;
                    float z = z_plane.at(rx, ry);
                    for (int x = first; x <= last; ++x, z += z_plane.dx) {
                        if (!depth_test || z < d[x]) {
                            d[x] = z;
                            c[x] = flat;
                            ++written;
                        }
                    }
                });
                break;
            case ShadeMode::gouraud: {
                const Plane q_plane = prepared.inv_w, i_plane = prepared.attribute_over_w[0];
                const Color tint = options.base;
                walk(ctx, prepared, [=, &written](int y, int first, int last, float rx, float ry) {
                    float* d = depth_out + std::size_t(y) * stride;
                    std::uint32_t* c = color_out + std::size_t(y) * stride;
                    for (int x = first; x <= last; ++x, rx += 1.0f) {
                        const float z = z_plane.at(rx, ry);
                        if (!depth_test || z < d[x]) {
                            d[x] = z;
                            c[x] = pack(scaled(tint, i_plane.at(rx, ry) / q_plane.at(rx, ry)));
                            ++written;
                        }
                    }
                });
                break;
            }
            default:
                walk(ctx, prepared, [=, &written](int y, int first, int last, float, float) {
                    std::fill(color_out + std::size_t(y) * stride + std::size_t(first),
                              color_out + std::size_t(y) * stride + std::size_t(last) + 1, base);
                    written += std::size_t(last - first + 1);
                });
                break;
        }
        pixels += written;
    };

    const std::size_t triangle_count = mesh.indices.size() / 3;
    stats.triangles_in = triangle_count;
    for (std::size_t t = 0; t < triangle_count; ++t) {
        const std::uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
        const ProjectedVertex &a = vertices[i0], &b = vertices[i1], &c = vertices[i2];
        if (a.reject_bits & b.reject_bits & c.reject_bits) {
            ++stats.culled;
            continue;
        }
        const std::uint32_t planes = a.clip_bits | b.clip_bits | c.clip_bits;
        if (planes & not_finite) {
            ++stats.culled;
            continue;
        }

        if (options.mode == ShadeMode::wireframe) {
            if (planes == 0) {
                const ProjectedVertex &p = a, &q = b, &r = c;
                const std::int64_t area = (std::int64_t(q.fx) - p.fx) * (std::int64_t(r.fy) - p.fy) -
                                          (std::int64_t(q.fy) - p.fy) * (std::int64_t(r.fx) - p.fx);
                if (area == 0 || (options.cull_back_faces && area > 0)) {
                    ++stats.culled;
                    continue;
                }
            } else if (options.cull_back_faces) {
                bool front = false;
                const ClipVertexInternal in[3] = {{clip_position(i0), {}}, {clip_position(i1), {}}, {clip_position(i2), {}}};
                clip_and_fan(in, planes, guard, {width, height}, [&](const WindowVertex& p, const WindowVertex& q, const WindowVertex& r) {
                    const std::int64_t area = (std::int64_t(q.fx) - p.fx) * (std::int64_t(r.fy) - p.fy) -
                                              (std::int64_t(q.fy) - p.fy) * (std::int64_t(r.fx) - p.fx);
                    front = front || area < 0;
                });
                if (!front) {
                    ++stats.culled;
                    continue;
                }
            }
            if (planes) ++stats.clipped;
            const glm::vec4 corner[3] = {clip_position(i0), clip_position(i1), clip_position(i2)};
            for (int e = 0; e < 3; ++e)
                pixels += draw_clipped_segment(target.color, corner[e], corner[(e + 1) % 3], planes, guard, options.base);
            continue;
        }

        if (planes == 0) {
            if (!prepare(ctx, a, b, c, prepared)) {
                ++stats.culled;
                continue;
            }
            shade(options.mode == ShadeMode::flat ? flat_color(i0, i1, i2) : base);
            continue;
        }
        ++stats.clipped;
        const ClipVertexInternal in[3] = {{clip_position(i0), {a.shade, 0, 0, 0}},
                                          {clip_position(i1), {b.shade, 0, 0, 0}},
                                          {clip_position(i2), {c.shade, 0, 0, 0}}};
        const std::uint32_t flat = options.mode == ShadeMode::flat ? flat_color(i0, i1, i2) : base;
        clip_and_fan(in, planes, guard, {width, height}, [&](const WindowVertex& p, const WindowVertex& q, const WindowVertex& r) {
            if (prepare(ctx, p, q, r, prepared)) shade(flat);
        });
    }
    stats.pixels = pixels;
    return stats;
}

void draw_triangle(RasterTarget& target, const std::array<ClipVertex, 3>& vertices,
                   const std::function<Color(const Fragment&)>& fragment, const TriangleOptions& options) {
    const int width = target.width(), height = target.height();
    if (width <= 0 || height <= 0) return;
    if (target.depth.size() != std::size_t(width) * std::size_t(height))
        target.depth.assign(std::size_t(width) * std::size_t(height), 1.0f);
    const float guard = guard_band(width, height);
    if (reject_bits(vertices[0].position) & reject_bits(vertices[1].position) & reject_bits(vertices[2].position))
        return;
    const Context ctx{{width, height}, options.cull_back_faces, FillMethod::edge_function, 4};
    Prepared prepared;
    auto each = [&](const WindowVertex& p, const WindowVertex& q, const WindowVertex& r) {
        if (!prepare(ctx, p, q, r, prepared)) return;
        walk(ctx, prepared, [&](int y, int first, int last, float rx, float ry) {
            for (int x = first; x <= last; ++x, rx += 1.0f) {
                const std::size_t at = std::size_t(y) * std::size_t(width) + std::size_t(x);
                const float z = prepared.depth.at(rx, ry);
                if (options.depth_test && !(z < target.depth[at])) continue;
                if (options.depth_write) target.depth[at] = z;
                Fragment f;
                f.x = x, f.y = y, f.depth = z;
                const float w = 1.0f / prepared.inv_w.at(rx, ry);
                for (int i = 0; i < 4; ++i) f.attributes[i] = prepared.attribute_over_w[i].at(rx, ry) * w;
                const Color out = fragment(f);
                std::memcpy(target.color.pixel(x, y), &out, 4);
            }
        });
    };
    const ClipVertexInternal in[3] = {{vertices[0].position, vertices[0].attributes},
                                      {vertices[1].position, vertices[1].attributes},
                                      {vertices[2].position, vertices[2].attributes}};
    const std::uint32_t planes = clip_bits(in[0].position, guard) | clip_bits(in[1].position, guard) | clip_bits(in[2].position, guard);
    if (planes & not_finite) return;
    if (planes == 0) {
        const WindowVertex w0 = to_window(in[0].position, in[0].attributes, float(width), float(height));
        const WindowVertex w1 = to_window(in[1].position, in[1].attributes, float(width), float(height));
        const WindowVertex w2 = to_window(in[2].position, in[2].attributes, float(width), float(height));
        each(w0, w1, w2);
    } else {
        clip_and_fan(in, planes, guard, {width, height}, each);
    }
}

}  // namespace sinew::raster
