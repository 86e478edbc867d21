#include <sinew/shadows/cascades.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>

namespace sinew::shadows {

namespace {

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

glm::vec3 transform_point(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

struct CameraFrame {
    glm::vec3 position, forward;
    glm::mat4 inverse_view;
    float tan_x, tan_y;
};

CameraFrame camera_frame(const CascadeCamera& camera) {
    CameraFrame f;
    f.inverse_view = glm::inverse(camera.view);
    f.position = glm::vec3(f.inverse_view[3]);
    f.forward = -glm::normalize(glm::vec3(f.inverse_view[2]));
    f.tan_y = std::tan(glm::radians(camera.fov_y_degrees) * 0.5f);
    f.tan_x = f.tan_y * camera.aspect;
    return f;
}

std::array<glm::vec3, 8> slice_corners(const CameraFrame& f, float near_depth, float far_depth) {
    std::array<glm::vec3, 8> corners;
    const float depths[2] = {near_depth, far_depth};
    const glm::vec2 signs[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int plane = 0; plane < 2; ++plane)
        for (int c = 0; c < 4; ++c) {
            const float d = depths[plane];
            const glm::vec3 view(signs[c].x * f.tan_x * d, signs[c].y * f.tan_y * d, -d);
            corners[std::size_t(plane * 4 + c)] = transform_point(f.inverse_view, view);
        }
    return corners;
}

// The smallest sphere around a frustum slice, centred on the view axis. It depends only on the
// depths and the field of view, so it is the same whichever way the camera turns.
void slice_sphere(const CameraFrame& f, float n, float far_depth, glm::vec3& center, float& radius) {
    const double k2 = double(f.tan_x) * f.tan_x + double(f.tan_y) * f.tan_y;
    double z = (double(far_depth) + n) * (1.0 + k2) * 0.5;
    if (z > far_depth) z = far_depth;
    const double near_distance = std::sqrt((z - n) * (z - n) + k2 * n * n);
    const double far_distance = std::sqrt((far_depth - z) * (far_depth - z) + k2 * double(far_depth) * far_depth);
    radius = float(std::max(near_distance, far_distance));
    center = f.position + f.forward * float(z);
}

float scene_top(const glm::mat4& rotation, const Aabb& scene_bounds) {
    float top = -std::numeric_limits<float>::infinity();
    if (scene_bounds.empty()) return top;
    for (const glm::vec3& c : scene_bounds.corners()) top = std::max(top, transform_point(rotation, c).z);
    return top;
}

// A plane n . x + d >= 0 on its inside.
struct Plane {
    glm::vec3 n;
    float d;
};

// The part of segment a..b inside every plane (Cyrus-Beck); false when none is.
bool clip_segment(glm::vec3 a, glm::vec3 b, std::span<const Plane> planes, glm::vec3& out_a, glm::vec3& out_b) {
    float t0 = 0.0f, t1 = 1.0f;
    const glm::vec3 dir = b - a;
    for (const Plane& p : planes) {
        const float start = glm::dot(p.n, a) + p.d, rate = glm::dot(p.n, dir);
        if (rate == 0.0f) {
            if (start < 0.0f) return false;
            continue;
        }
        const float t = -start / rate;
        if (rate > 0.0f)
            t0 = std::max(t0, t);
        else
            t1 = std::min(t1, t);
        if (t0 > t1) return false;
    }
    out_a = a + dir * t0;
    out_b = a + dir * t1;
    return true;
}

// Calls add(p) for every vertex of a frustum slice cut to a box (world points). The cut is
// convex and each of its vertices lies on an edge of one of the two, so the edges of each
// clipped to the other give them all. False when the two do not meet.
template <class Add>
bool slice_box_cut(const std::array<glm::vec3, 8>& corners, const Aabb& box, Add&& add) {
    // Slice corners go round the near face then the far one; Aabb::corners() count in binary.
    static constexpr int slice_edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                               {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    static constexpr int box_edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                             {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    // The box a hair larger, so a flat one (a ground plane) still meets the slice's edges.
    const glm::vec3 slack = glm::vec3(1e-4f * glm::length(box.max - box.min) + 1e-5f);
    const glm::vec3 bmin = box.min - slack, bmax = box.max + slack;
    const Plane box_planes[6] = {{{1, 0, 0}, -bmin.x}, {{-1, 0, 0}, bmax.x}, {{0, 1, 0}, -bmin.y},
                                 {{0, -1, 0}, bmax.y}, {{0, 0, 1}, -bmin.z}, {{0, 0, -1}, bmax.z}};
    // The slice's faces, inward: near 0123, far 4567, then the four sides.
    glm::vec3 centroid(0.0f);
    for (const glm::vec3& c : corners) centroid += c * 0.125f;
    static constexpr int faces[6][3] = {{0, 1, 2}, {4, 6, 5}, {0, 4, 5}, {1, 5, 6}, {2, 6, 7}, {3, 7, 4}};
    Plane slice_planes[6];
    for (int f = 0; f < 6; ++f) {
        const glm::vec3 a = corners[std::size_t(faces[f][0])], b = corners[std::size_t(faces[f][1])],
                        c = corners[std::size_t(faces[f][2])];
        glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        if (glm::dot(n, centroid - a) < 0.0f) n = -n;
        // A hair outward too, so an edge lying in a face is not lost to rounding.
        slice_planes[f] = {n, -glm::dot(n, a) + slack.x};
    }
    bool any = false;
    const auto box_corners = Aabb{bmin, bmax}.corners();
    glm::vec3 a, b;
    for (int e = 0; e < 12; ++e) {
        if (clip_segment(corners[std::size_t(slice_edges[e][0])], corners[std::size_t(slice_edges[e][1])], box_planes,
                         a, b)) {
            add(a);
            add(b);
            any = true;
        }
        if (clip_segment(box_corners[std::size_t(box_edges[e][0])], box_corners[std::size_t(box_edges[e][1])],
                         slice_planes, a, b)) {
            add(a);
            add(b);
            any = true;
        }
    }
    return any;
}

// The light-view x, y bounds of a frustum slice cut to a box; false when the two do not meet.
bool slice_box_bounds(const std::array<glm::vec3, 8>& corners, const Aabb& box, const glm::mat4& light_view,
                      glm::vec2& lo, glm::vec2& hi) {
    lo = glm::vec2(std::numeric_limits<float>::infinity());
    hi = -lo;
    return slice_box_cut(corners, box, [&](glm::vec3 p) {
        const glm::vec2 l(transform_point(light_view, p));
        lo = glm::min(lo, l);
        hi = glm::max(hi, l);
    });
}

}  // namespace

std::string CascadeCamera::validate() const {
    if (!(near_plane > 0.0f)) return "cascades: near " + number(near_plane) + " must be greater than 0";
    if (!(far_plane > near_plane))
        return "cascades: far " + number(far_plane) + " must be greater than near " + number(near_plane);
    if (!std::isfinite(far_plane)) return "cascades: far " + number(far_plane) + " must be finite";
    // A camera on its target (or with up along its view) gives lookAt a NaN matrix.
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(view[c][r])) return "cascades: the view matrix is not finite";
    if (!(std::abs(glm::determinant(glm::mat3(view))) > 1e-6f)) return "cascades: the view matrix is not invertible";
    if (!(fov_y_degrees > 0.0f && fov_y_degrees < 180.0f))
        return "cascades: fov " + number(fov_y_degrees) + " is outside (0, 180) degrees";
    if (!(aspect > 0.0f) || !std::isfinite(aspect)) return "cascades: aspect " + number(aspect) + " must be positive";
    return {};
}

std::string CascadeSettings::validate() const {
    if (count < 1 || count > max_cascades)
        return "cascades: count " + std::to_string(count) + " is outside 1.." + std::to_string(max_cascades);
    if (!(lambda >= 0.0f && lambda <= 1.0f)) return "cascades: lambda " + number(lambda) + " is outside 0..1";
    if (resolution < 16 || resolution > 8192)
        return "cascades: resolution " + std::to_string(resolution) + " is outside 16..8192";
    if (!(far_margin >= 0.0f && far_margin <= 1.0f))
        return "cascades: far margin " + number(far_margin) + " is outside 0..1";
    if (!(blend_band >= 0.0f && blend_band <= 0.5f))
        return "cascades: blend band " + number(blend_band) + " is outside 0..0.5";
    if (use_split_override) {
        if (!(split_override[0] > 0.0f)) return "cascades: split 0 (" + number(split_override[0]) + ") must be > 0";
        for (int i = 1; i <= count; ++i)
            if (!(split_override[std::size_t(i)] > split_override[std::size_t(i - 1)]))
                return "cascades: split " + std::to_string(i) + " (" + number(split_override[std::size_t(i)]) +
                       ") must be greater than split " + std::to_string(i - 1);
    }
    return {};
}

bool view_depth_range(const CascadeCamera& camera, const Aabb& bounds, float& lo, float& hi) {
    const Aabb scene_bounds = usable_bounds(bounds);
    if (scene_bounds.empty() || !camera.validate().empty()) return false;
    const CameraFrame frame = camera_frame(camera);
    float depth_lo = std::numeric_limits<float>::infinity(), depth_hi = -depth_lo;
    const bool any = slice_box_cut(slice_corners(frame, camera.near_plane, camera.far_plane), scene_bounds,
                                   [&](glm::vec3 p) {
                                       const float d = glm::dot(p - frame.position, frame.forward);
                                       depth_lo = std::min(depth_lo, d);
                                       depth_hi = std::max(depth_hi, d);
                                   });
    if (!any) return false;
    // The cut is padded by a hair for rounding: keep it inside near..far.
    lo = std::clamp(depth_lo, camera.near_plane, camera.far_plane);
    hi = std::clamp(depth_hi, camera.near_plane, camera.far_plane);
    return true;
}

void practical_splits(float near_plane, float far_plane, float lambda, std::span<float> out) {
    if (out.empty()) return;
    const int m = int(out.size()) - 1;
    out[0] = near_plane;
    const double n = near_plane, f = far_plane;
    for (int i = 1; i < m; ++i) {
        const double t = double(i) / m;
        const double log_split = n * std::pow(f / n, t);
        const double uniform_split = n + (f - n) * t;
        out[std::size_t(i)] = float(lambda * log_split + (1.0 - lambda) * uniform_split);
    }
    if (m > 0) out[std::size_t(m)] = far_plane;
}

glm::vec3 unit_light_direction(glm::vec3 direction) {
    // Scaled by its largest component first, so a long finite vector does not overflow the
    // length (1e20 squared is past float).
    const float largest = std::max({std::abs(direction.x), std::abs(direction.y), std::abs(direction.z)});
    if (!std::isfinite(largest) || !(largest > 0.0f)) return {0, -1, 0};
    const glm::vec3 scaled = direction / largest;  // its length is 1 to sqrt(3)
    return scaled / glm::length(scaled);
}

Aabb usable_bounds(const Aabb& bounds) {
    if (bounds.empty()) return bounds;
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(bounds.min[a]) || !std::isfinite(bounds.max[a])) return Aabb{};
    return bounds;
}

glm::mat4 light_rotation(glm::vec3 light_direction) {
    const glm::vec3 d = unit_light_direction(light_direction);
    const glm::vec3 up = std::abs(d.y) > 0.99f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
    return glm::lookAt(glm::vec3(0.0f), d, up);
}

std::array<glm::vec3, 8> frustum_slice_corners(const CascadeCamera& camera, float near_depth, float far_depth) {
    return slice_corners(camera_frame(camera), near_depth, far_depth);
}

CascadeSet compute_cascades(const CascadeSettings& settings, const CascadeCamera& camera, glm::vec3 light_direction,
                            const Aabb& bounds) {
    CascadeSet set;
    if (!settings.validate().empty() || !camera.validate().empty()) return set;
    const Aabb scene_bounds = usable_bounds(bounds);
    set.count = settings.count;
    set.resolution = settings.resolution;
    set.blend_band = settings.blend_band;
    set.light_direction = unit_light_direction(light_direction);

    const std::span<float> splits(set.splits.data(), std::size_t(set.count) + 1);
    if (settings.use_split_override) {
        std::copy_n(settings.split_override.begin(), splits.size(), splits.begin());
    } else if (settings.depth_fit) {
        if (scene_bounds.empty()) return CascadeSet{};
        float lo = camera.near_plane, hi = camera.far_plane;
        if (view_depth_range(camera, scene_bounds, lo, hi)) {
            // Out to a grid of eighth octaves, so that small camera moves leave the splits, and
            // so the texel sizes, as they are: a range that follows the camera continuously
            // would make every cascade swim.
            lo = std::max(camera.near_plane, std::exp2(std::floor(std::log2(lo) * 8.0f) / 8.0f));
            hi = std::min(camera.far_plane, std::exp2(std::ceil(std::log2(hi) * 8.0f) / 8.0f));
        }
        // A range of at least a thousandth of far, so the splits stay strictly increasing.
        hi = std::max(hi, std::min(camera.far_plane, lo + camera.far_plane * 1e-3f));
        lo = std::min(lo, hi - camera.far_plane * 1e-3f);
        practical_splits(std::max(lo, camera.near_plane), hi, settings.lambda, splits);
    } else {
        practical_splits(camera.near_plane, camera.far_plane, settings.lambda, splits);
    }

    const CameraFrame frame = camera_frame(camera);
    const glm::mat4 rotation = light_rotation(set.light_direction);
    set.light_space = rotation;
    const float top = scene_top(rotation, scene_bounds);
    const float resolution = float(settings.resolution);

    for (int i = 0; i < set.count; ++i) {
        Cascade& c = set.cascades[std::size_t(i)];
        c.near = splits[std::size_t(i)];
        c.far = splits[std::size_t(i) + 1];
        c.fit_near = i == 0 ? c.near : c.near - settings.blend_band * (c.near - splits[std::size_t(i) - 1]);
        c.corners = slice_corners(frame, c.fit_near, c.far);
        slice_sphere(frame, c.fit_near, c.far, c.sphere_center, c.sphere_radius);

        glm::vec2 center, half;
        float z_low, z_high;
        if (settings.stable) {
            // One texel of margin, so snapping the centre by up to half a texel keeps the sphere in.
            const float r = c.sphere_radius * (i > 0 ? 1.0f + settings.far_margin : 1.0f);
            const float h = r * resolution / (resolution - 2.0f);
            const float texel = 2.0f * h / resolution;
            const glm::vec3 s = transform_point(rotation, c.sphere_center);
            center = glm::vec2(std::round(s.x / texel) * texel, std::round(s.y / texel) * texel);
            half = glm::vec2(h);
            // Depth range on a coarse grid too, so sub-texel moves leave depth values unchanged.
            const float step = r / 8.0f;
            z_low = std::floor((s.z - r) / step) * step;
            z_high = std::ceil((s.z + r) / step) * step;
            c.texel_world_size = texel;
        } else {
            glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
            for (const glm::vec3& p : c.corners) {
                const glm::vec3 l = transform_point(rotation, p);
                lo = glm::min(lo, l);
                hi = glm::max(hi, l);
            }
            center = (glm::vec2(lo) + glm::vec2(hi)) * 0.5f;
            half = (glm::vec2(hi) - glm::vec2(lo)) * 0.5f;
            z_low = lo.z;
            z_high = hi.z;
            c.texel_world_size = 2.0f * std::max(half.x, half.y) / resolution;
        }
        // Toward the light: every caster of the scene, so nothing loses its shadow at an edge.
        z_high = std::max(z_high, top);
        // A little slack both ways so geometry exactly on a bound is not clipped by rounding.
        const float pad = std::max(c.texel_world_size, (z_high - z_low) * 1e-4f);
        z_low -= pad;
        z_high += pad;

        c.light_view = glm::translate(glm::mat4(1.0f), -glm::vec3(center, z_high)) * rotation;
        const float depth = z_high - z_low;
        c.light_projection = glm::ortho(-half.x, half.x, -half.y, half.y, 0.0f, depth);
        c.light_view_proj = c.light_projection * c.light_view;
        c.box_min = glm::vec3(-half, -depth);
        c.box_max = glm::vec3(half, 0.0f);
        // The receivers: the slice, cut to the scene's bounds when there are some.
        glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
        if (scene_bounds.empty()) {
            for (const glm::vec3& p : c.corners) {
                const glm::vec2 l(transform_point(c.light_view, p));
                lo = glm::min(lo, l);
                hi = glm::max(hi, l);
            }
        } else if (!slice_box_bounds(c.corners, scene_bounds, c.light_view, lo, hi)) {
            // Nothing receives: an inverted rectangle that no caster's x, y range can overlap.
            c.receiver_min = glm::vec2(std::numeric_limits<float>::infinity());
            c.receiver_max = glm::vec2(-std::numeric_limits<float>::infinity());
            continue;
        }
        const float margin = receiver_margin_texels * c.texel_world_size;
        c.receiver_min = glm::max(lo - margin, glm::vec2(c.box_min));
        c.receiver_max = glm::min(hi + margin, glm::vec2(c.box_max));
    }
    return set;
}

bool cascade_touches(const Cascade& cascade, const Aabb& world_box) {
    if (world_box.empty()) return false;
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (const glm::vec3& p : world_box.corners()) {
        const glm::vec3 l = transform_point(cascade.light_view, p);
        lo = glm::min(lo, l);
        hi = glm::max(hi, l);
    }
    return lo.x <= cascade.receiver_max.x && hi.x >= cascade.receiver_min.x && lo.y <= cascade.receiver_max.y &&
           hi.y >= cascade.receiver_min.y && lo.z <= cascade.box_max.z && hi.z >= cascade.box_min.z;
}

unsigned cascade_mask(const CascadeSet& set, const Aabb& world_box) {
    unsigned mask = 0;
    for (int i = 0; i < set.count; ++i)
        if (cascade_touches(set.cascades[std::size_t(i)], world_box)) mask |= 1u << i;
    return mask;
}

glm::vec3 shadow_texel_position(const Cascade& cascade, int resolution, glm::vec3 world) {
    const glm::vec4 clip = cascade.light_view_proj * glm::vec4(world, 1.0f);
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    return {(ndc.x * 0.5f + 0.5f) * float(resolution), (ndc.y * 0.5f + 0.5f) * float(resolution), ndc.z * 0.5f + 0.5f};
}

std::array<glm::vec3, 8> light_box_corners(const Cascade& c) {
    const glm::mat4 to_world = glm::inverse(c.light_view);
    std::array<glm::vec3, 8> corners;
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 l((i & 1) ? c.box_max.x : c.box_min.x, (i & 2) ? c.box_max.y : c.box_min.y,
                          (i & 4) ? c.box_max.z : c.box_min.z);
        corners[std::size_t(i)] = glm::vec3(to_world * glm::vec4(l, 1.0f));
    }
    return corners;
}

}  // namespace sinew::shadows
