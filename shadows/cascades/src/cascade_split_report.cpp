// The split report: labelled pictures of a CascadeSet and the page that shows them.
#include <sinew/raster/raster.hpp>
#include <sinew/raster/text.hpp>
#include <sinew/shadows/cascade_colors.hpp>
#include <sinew/shadows/cascade_report.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace sinew::shadows {

namespace {

using raster::Color;
using raster::Image;

constexpr Color background{24, 24, 28, 255};
constexpr Color ink{232, 232, 232, 255};
constexpr Color muted{150, 150, 158, 255};
constexpr Color grid{48, 48, 56, 255};
constexpr Color bounds_color{170, 150, 110, 255};
constexpr Color light_color{255, 236, 150, 255};
constexpr int text_scale = 2;

template <class... T>
std::string format(const char* f, T... values) {
    char text[2048];
    std::snprintf(text, sizeof text, f, values...);
    return text;
}

// Three significant digits, without exponents for the values a scene has.
std::string number(double v) {
    if (v == 0.0) return "0";
    const double a = std::abs(v);
    if (a >= 1e5 || a < 1e-4) return format("%.3g", v);
    const int digits = std::max(0, 2 - int(std::floor(std::log10(a))));
    return format("%.*f", digits, v);
}

Color to_color(glm::vec3 c, float scale = 1.0f) {
    auto channel = [&](float v) { return std::uint8_t(std::clamp(v * scale, 0.0f, 1.0f) * 255.0f + 0.5f); };
    return {channel(c.r), channel(c.g), channel(c.b), 255};
}

Color cascade_color(int i, float scale = 1.0f) { return to_color(cascade_colors[std::size_t(i % max_cascades)], scale); }

Color mix(Color a, Color b, float t) {
    auto m = [&](std::uint8_t x, std::uint8_t y) { return std::uint8_t(std::lround(x + (y - x) * t)); };
    return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b), 255};
}

Image blank(int width, int height) {
    Image image(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) raster::set_pixel(image, x, y, background);
    return image;
}

void fill_rect(Image& image, int x0, int y0, int x1, int y1, Color color) {
    for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
        for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) raster::set_pixel(image, x, y, color);
}

// A line of thickness t pixels; dash > 0 draws dash pixels on, dash off.
void line(Image& image, glm::vec2 a, glm::vec2 b, Color color, int thickness = 1, int dash = 0) {
    if (!std::isfinite(a.x + a.y + b.x + b.y)) return;
    const glm::ivec2 size(image.width, image.height);
    // Far off-image ends would make the walk long: clamp to a generous box around the image.
    const glm::vec2 lo(-4.0f * float(size.x), -4.0f * float(size.y)), hi(5.0f * float(size.x), 5.0f * float(size.y));
    a = glm::clamp(a, lo, hi);
    b = glm::clamp(b, lo, hi);
    int step = 0;
    const int offset = -(thickness - 1) / 2;
    raster::for_each_line_pixel(glm::ivec2(glm::floor(a)), glm::ivec2(glm::floor(b)), [&](int x, int y) {
        const bool on = dash <= 0 || (step++ / dash) % 2 == 0;
        if (!on) return;
        for (int dy = 0; dy < thickness; ++dy)
            for (int dx = 0; dx < thickness; ++dx) raster::set_pixel(image, x + dx + offset, y + dy + offset, color);
    });
}

void circle(Image& image, glm::vec2 center, float radius, Color color, int dash = 0) {
    const int n = std::clamp(int(radius * 0.8f), 24, 720);
    for (int i = 0; i < n; ++i) {
        if (dash > 0 && (i / dash) % 2) continue;
        const float a0 = 6.2831853f * float(i) / float(n), a1 = 6.2831853f * float(i + 1) / float(n);
        line(image, center + radius * glm::vec2(std::cos(a0), std::sin(a0)),
             center + radius * glm::vec2(std::cos(a1), std::sin(a1)), color);
    }
}

void arrow(Image& image, glm::vec2 from, glm::vec2 to, Color color, int thickness = 2) {
    line(image, from, to, color, thickness);
    const glm::vec2 d = to - from;
    const float length = glm::length(d);
    if (length < 1e-3f) return;
    const glm::vec2 u = d / length, n(-u.y, u.x);
    const float head = std::min(12.0f, length * 0.4f);
    line(image, to, to - u * head + n * head * 0.5f, color, thickness);
    line(image, to, to - u * head - n * head * 0.5f, color, thickness);
}

// Cuts the segment a-b to the rectangle lo..hi (Liang-Barsky); false when none of it is inside.
bool clip_segment(glm::vec2& a, glm::vec2& b, glm::vec2 lo, glm::vec2 hi) {
    float t0 = 0.0f, t1 = 1.0f;
    const glm::vec2 d = b - a;
    const float p[4] = {-d.x, d.x, -d.y, d.y};
    const float q[4] = {a.x - lo.x, hi.x - a.x, a.y - lo.y, hi.y - a.y};
    for (int k = 0; k < 4; ++k) {
        if (p[k] == 0.0f) {
            if (q[k] < 0.0f) return false;
            continue;
        }
        const float t = q[k] / p[k];
        if (p[k] < 0.0f) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
        if (t0 > t1) return false;
    }
    const glm::vec2 start = a;
    a = start + d * t0;
    b = start + d * t1;
    return true;
}

// Text on a backdrop, so it reads over lines; anchor_x 0 left, 0.5 centred, 1 right.
void label(Image& image, int x, int y, const std::string& text, Color color, float anchor_x = 0.0f,
           int scale = text_scale) {
    const int w = raster::text_width(text, scale), h = raster::glyph_ascent * scale;
    x -= int(float(w) * anchor_x);
    x = std::clamp(x, 2, std::max(2, image.width - w - 2));
    y = std::clamp(y, 2, std::max(2, image.height - h - 2));
    fill_rect(image, x - 2, y - 2, x + w + 2, y + h + 2, background);
    raster::draw_text(image, x, y, text, color, scale);
}

// Edges of a box whose corner index bits are x, y, z, through a projection to pixels.
template <class Project>
void box_edges(Image& image, const std::array<glm::vec3, 8>& c, Project&& project, Color color, int dash = 0) {
    for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1)
            if (!(i & bit)) line(image, project(c[std::size_t(i)]), project(c[std::size_t(i | bit)]), color, 1, dash);
}

// A readable length for a scale bar: 1, 2 or 5 times a power of ten, at most `at_most`.
float round_length(float at_most) {
    const float p = std::pow(10.0f, std::floor(std::log10(at_most)));
    for (float m : {5.0f, 2.0f, 1.0f})
        if (m * p <= at_most) return m * p;
    return p;
}

int legend_lines(const CascadeSet& set) { return set.count + 2; }

void draw_legend(Image& image, int y, const CascadeSet& set, const Aabb& bounds, glm::vec3 light) {
    const int row = 13 * text_scale;
    for (int i = 0; i < set.count; ++i) {
        const Cascade& c = set.cascades[std::size_t(i)];
        const int top = y + i * row;
        fill_rect(image, 16, top, 16 + 7 * text_scale, top + 7 * text_scale, cascade_color(i));
        label(image, 16 + 10 * text_scale, top,
              format("C%d  near %s  far %s  texel %s  sphere r %s", i, number(c.near).c_str(), number(c.far).c_str(),
                     number(c.texel_world_size).c_str(), number(c.sphere_radius).c_str()),
              ink);
    }
    const int top = y + set.count * row;
    line(image, {16, float(top + 6)}, {16 + 7 * text_scale, float(top + 6)}, ink, 2);
    label(image, 16 + 10 * text_scale, top, "camera frustum and split planes", ink);
    line(image, {16, float(top + row + 6)}, {16 + 7 * text_scale, float(top + row + 6)}, bounds_color, 2, 4);
    label(image, 16 + 10 * text_scale, top + row,
          bounds.empty() ? format("no scene bounds;  light (%.2f, %.2f, %.2f)", double(light.x), double(light.y),
                                  double(light.z))
                         : format("scene bounds;  light (%.2f, %.2f, %.2f)", double(light.x), double(light.y),
                                  double(light.z)),
          bounds.empty() ? muted : bounds_color);
}

struct CameraAxes {
    glm::vec3 eye, forward, up, right;
    float tan_y;
};

CameraAxes camera_axes(const CascadeCamera& camera) {
    const glm::mat4 inverse = glm::inverse(camera.view);
    return {glm::vec3(inverse[3]), -glm::normalize(glm::vec3(inverse[2])), glm::normalize(glm::vec3(inverse[1])),
            glm::normalize(glm::vec3(inverse[0])), std::tan(glm::radians(camera.fov_y_degrees) * 0.5f)};
}

// ---- Log-log plots ---------------------------------------------------------------------------

struct LogPlot {
    Image& image;
    int left, top, right, bottom;  // the plot area in pixels
    double x0, x1, y0, y1;         // log10 of the ranges

    glm::vec2 at(double x, double y) const {
        const double u = (std::log10(x) - x0) / (x1 - x0), v = (std::log10(y) - y0) / (y1 - y0);
        return {float(left + u * (right - left)), float(bottom - v * (bottom - top))};
    }

    void axes(const std::string& x_title, const std::string& y_title) const {
        // Grid and tick labels at 1, 2, 5 per decade (labels where they do not crowd).
        for (int axis = 0; axis < 2; ++axis) {
            const double lo = axis == 0 ? x0 : y0, hi = axis == 0 ? x1 : y1;
            int last_label = -100000;
            for (int decade = int(std::floor(lo)); decade <= int(std::ceil(hi)); ++decade)
                for (int m = 1; m <= 9; ++m) {
                    const double value = m * std::pow(10.0, decade), l = std::log10(value);
                    if (l < lo - 1e-9 || l > hi + 1e-9) continue;
                    const bool major = m == 1;
                    const glm::vec2 p = axis == 0 ? at(value, std::pow(10.0, y0)) : at(std::pow(10.0, x0), value);
                    if (axis == 0)
                        line(image, {p.x, float(top)}, {p.x, float(bottom)}, major ? mix(grid, muted, 0.3f) : grid);
                    else
                        line(image, {float(left), p.y}, {float(right), p.y}, major ? mix(grid, muted, 0.3f) : grid);
                    if (m != 1 && m != 2 && m != 5) continue;
                    const std::string text = format("%g", value);
                    const int position = axis == 0 ? int(p.x) : int(p.y);
                    const int spacing = axis == 0 ? raster::text_width(text, text_scale) + 16 : 12 * text_scale;
                    if (std::abs(position - last_label) < spacing) continue;
                    last_label = position;
                    if (axis == 0)
                        label(image, int(p.x), bottom + 8, text, muted, 0.5f);
                    else
                        label(image, left - 8, int(p.y) - 7, text, muted, 1.0f);
                }
        }
        line(image, {float(left), float(bottom)}, {float(right), float(bottom)}, ink);
        line(image, {float(left), float(top)}, {float(left), float(bottom)}, ink);
        label(image, (left + right) / 2, bottom + 30, x_title, ink, 0.5f);
        label(image, left, top - 26, y_title, ink, 0.0f);
    }
};

// Values of f(d) on log-spaced view depths, as polylines (0: no value there); color_of(d) the
// colour at d.
template <class F, class C>
void curve(const LogPlot& plot, F&& f, C&& color_of, int thickness, int dash) {
    const int n = 900;
    glm::vec2 previous(0.0f);
    bool have = false;
    for (int i = 0; i <= n; ++i) {
        const double d = std::pow(10.0, plot.x0 + (plot.x1 - plot.x0) * double(i) / n);
        const double v = f(float(d));
        if (!(v > 0.0) || !std::isfinite(v)) {
            have = false;
            continue;
        }
        glm::vec2 p = plot.at(d, v);
        p.y = std::clamp(p.y, float(plot.top), float(plot.bottom));
        if (have) line(plot.image, previous, p, color_of(float(d)), thickness, dash);
        previous = p;
        have = true;
    }
}

int cascade_at(const CascadeSet& set, float view_depth) {
    if (set.count <= 0 || view_depth < set.splits[0] || view_depth > set.splits[std::size_t(set.count)]) return -1;
    int i = 0;
    while (i + 1 < set.count && view_depth >= set.splits[std::size_t(i) + 1]) ++i;
    return i;
}

// Curve styles: the chosen split in its cascades' colours, thick; the others dashed.
struct CurveStyle {
    Color color;
    int thickness, dash;
};
CurveStyle curve_style(std::size_t index) {
    static constexpr CurveStyle styles[] = {{ink, 3, 0}, {{150, 150, 158, 255}, 2, 9}, {{255, 255, 255, 255}, 2, 4},
                                            {{200, 160, 255, 255}, 2, 0}};
    return styles[std::min<std::size_t>(index, 3)];
}

template <class F>
Image plot_image(const CascadeReport& report, const CascadeCamera& camera, int width, const std::string& y_title, F&& value,
                 bool unit_line) {
    const int height = 520;
    Image image = blank(width, height);
    float d_lo = std::numeric_limits<float>::infinity(), d_hi = 0;
    double v_lo = std::numeric_limits<double>::infinity(), v_hi = 0;
    for (const ReportCurve& c : report.curves) {
        if (c.set.count <= 0) continue;
        d_lo = std::min(d_lo, c.set.splits[0]);
        d_hi = std::max(d_hi, c.set.splits[std::size_t(c.set.count)]);
    }
    if (!(d_hi > d_lo)) return image;
    for (const ReportCurve& c : report.curves)
        for (int i = 0; i <= 200; ++i) {
            const float d = d_lo * std::pow(d_hi / d_lo, float(i) / 200.0f);
            const double v = value(c.set, d);
            if (v > 0 && std::isfinite(v)) v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
        }
    if (unit_line) v_lo = std::min(v_lo, 0.5), v_hi = std::max(v_hi, 2.0);
    if (!(v_hi >= v_lo)) return image;
    const LogPlot plot{image, 100, 60, width - 24, height - 200, std::log10(double(d_lo)), std::log10(double(d_hi)),
                       std::log10(v_lo) - 0.15, std::log10(v_hi) + 0.15};
    plot.axes("view distance (world units, log scale)", y_title);
    if (unit_line) {
        const glm::vec2 a = plot.at(std::pow(10.0, plot.x0), 1.0), b = plot.at(std::pow(10.0, plot.x1), 1.0);
        line(image, a, b, light_color, 1, 6);
        label(image, 24, height - 56, "dotted: 1 texel per pixel; above it the map is finer than the screen shows,",
              light_color);
        label(image, 24, height - 30 + 22, "below it one texel spans several pixels (blocky edges)", light_color);
    }
    for (std::size_t k = report.curves.size(); k-- > 0;) {
        const ReportCurve& c = report.curves[k];
        if (c.set.count <= 0) continue;
        const CurveStyle style = curve_style(k);
        curve(
            plot, [&](float d) { return value(c.set, d); },
            [&](float d) { return k == 0 ? cascade_color(std::max(0, cascade_at(c.set, d))) : style.color; },
            style.thickness, style.dash);
    }
    // The legend below the plot.
    int y = plot.bottom + 60;
    for (std::size_t k = 0; k < report.curves.size(); ++k) {
        const CurveStyle style = curve_style(k);
        const int x = 24 + int(k % 2) * (width / 2);
        if (k == 0) {
            for (int i = 0; i < report.curves[0].set.count; ++i)
                line(image, {float(x + i * 12), float(y + 6)}, {float(x + i * 12 + 11), float(y + 6)}, cascade_color(i),
                     3);
        } else {
            line(image, {float(x), float(y + 6)}, {float(x + 47), float(y + 6)}, style.color, style.thickness, style.dash);
        }
        label(image, x + 58, y, report.curves[k].label, ink);
        if (k % 2 == 1) y += 26;
    }
    (void)camera;
    return image;
}

// Framed on cascades 0..frame_count-1 (those past it run off the picture).
Image side_view(const CascadeSet& set, const CascadeCamera& camera, glm::vec3 light_direction, const Aabb& bounds,
                int width, int frame_count) {
    const CameraAxes axes = camera_axes(camera);
    frame_count = std::clamp(frame_count, 1, set.count);
    const float far_depth = set.splits[std::size_t(frame_count)];
    // View space: depth along forward (right), height along up (up the image).
    auto to_view = [&](glm::vec3 p) {
        const glm::vec3 d = p - axes.eye;
        return glm::vec2(glm::dot(d, axes.forward), glm::dot(d, axes.up));
    };
    glm::vec2 lo(-0.04f * far_depth, -axes.tan_y * far_depth), hi(far_depth * 1.04f, axes.tan_y * far_depth);
    for (int i = 0; i < frame_count; ++i) {
        const Cascade& c = set.cascades[std::size_t(i)];
        const glm::vec2 s = to_view(c.sphere_center);
        lo.y = std::min(lo.y, s.y - c.sphere_radius);
        hi.y = std::max(hi.y, s.y + c.sphere_radius);
    }
    const int margin = 30, label_band = 40;
    const float scale = std::min(float(width - 2 * margin) / (hi.x - lo.x), 640.0f / (hi.y - lo.y));
    const int height = int((hi.y - lo.y) * scale) + 2 * margin + label_band + 30;
    Image image = blank(width, height);
    const float x_origin = float(width) * 0.5f - (hi.x + lo.x) * 0.5f * scale;
    auto px = [&](glm::vec2 v) {
        return glm::vec2(x_origin + v.x * scale, float(margin + label_band) + (hi.y - v.y) * scale);
    };
    // Each cascade's slice filled faintly, its sphere dashed.
    for (int i = 0; i < set.count; ++i) {
        const Cascade& c = set.cascades[std::size_t(i)];
        const glm::vec2 a = px({c.near, -axes.tan_y * c.near}), b = px({c.far, -axes.tan_y * c.far}),
                        cc = px({c.far, axes.tan_y * c.far}), d = px({c.near, axes.tan_y * c.near});
        const Color fill = mix(background, cascade_color(i), 0.22f);
        const glm::ivec2 size(image.width, image.height);
        auto plot = [&](int x, int y) { raster::set_pixel(image, x, y, fill); };
        raster::for_each_triangle_pixel(a, b, cc, size, plot);
        raster::for_each_triangle_pixel(a, cc, d, size, plot);
        circle(image, px(to_view(c.sphere_center)), c.sphere_radius * scale, cascade_color(i, 0.8f), 3);
    }
    if (!bounds.empty()) box_edges(image, bounds.corners(), [&](glm::vec3 p) { return px(to_view(p)); }, bounds_color, 4);
    // The frustum and the split planes, each labelled with its depth above it.
    const glm::vec2 eye = px({0.0f, 0.0f});
    const float end = set.splits[std::size_t(set.count)];
    line(image, eye, px({end, axes.tan_y * end}), ink);
    line(image, eye, px({end, -axes.tan_y * end}), ink);
    line(image, eye, px({end, 0.0f}), muted, 1, 5);
    int last_right = -1000;  // the right edge of the last split label: they must not overlap
    for (int i = 0; i <= set.count; ++i) {
        const float d = set.splits[std::size_t(i)];
        const Color color = i == 0 || i == set.count ? ink : cascade_color(i - 1);
        const glm::vec2 top = px({d, axes.tan_y * d}), bottom = px({d, -axes.tan_y * d});
        line(image, top, bottom, color, 2);
        const std::string text = number(d);
        const int w = raster::text_width(text, text_scale);
        const int left = int(top.x) - w / 2;
        if (left > last_right + 10 && top.x < float(width)) {
            label(image, int(top.x), margin, text, color, 0.5f);
            last_right = left + w;
        }
    }
    label(image, int(eye.x) + 4, int(eye.y) + 8, "camera", ink);
    // The light's direction in this plane.
    const glm::vec3 l = glm::normalize(light_direction);
    const glm::vec2 dir(glm::dot(l, axes.forward), glm::dot(l, axes.up));
    const glm::vec2 center(float(width) - 90.0f, float(margin + label_band) + 60.0f);
    if (glm::length(dir) > 1e-3f) {
        const glm::vec2 u = glm::normalize(glm::vec2(dir.x, -dir.y));
        arrow(image, center - u * 40.0f, center + u * 40.0f, light_color);
    }
    label(image, int(center.x), int(center.y) + 48, "light", light_color, 0.5f);
    label(image, 16, height - 26, "side view: depth right, camera up upward; dashed: spheres", muted);
    return image;
}

}  // namespace

glm::vec3 texel_density_color(float texels_per_pixel) {
    static constexpr glm::vec3 stops[5] = {
        {1.0f, 0.15f, 0.1f}, {1.0f, 0.6f, 0.1f}, {0.2f, 0.9f, 0.3f}, {0.2f, 0.8f, 1.0f}, {0.3f, 0.35f, 1.0f}};
    const float l = std::clamp(std::log2(std::max(texels_per_pixel, 1e-30f)), -3.0f, 3.0f);
    const float u = (l + 3.0f) / 1.5f;  // 0..4
    const int i = std::min(3, int(u));
    return glm::mix(stops[i], stops[i + 1], u - float(i));
}

void draw_texel_density_legend(Image& image) {
    const int scale = image.width >= 480 ? 2 : 1;
    const int bar_w = 96 * scale, bar_h = 8 * scale, x0 = 8, y0 = 8;
    const int box_w = bar_w + 16, box_h = bar_h + 12 * scale * 2 + 20;
    fill_rect(image, x0 - 4, y0 - 4, x0 + box_w, y0 + box_h, background);
    raster::draw_text(image, x0, y0, "shadow texels/pixel", ink, scale);
    const int bar_y = y0 + 11 * scale;
    for (int x = 0; x < bar_w; ++x) {
        const float l = -3.0f + 6.0f * (float(x) + 0.5f) / float(bar_w);
        fill_rect(image, x0 + x, bar_y, x0 + x + 1, bar_y + bar_h, to_color(texel_density_color(std::exp2(l))));
    }
    const int label_y = bar_y + bar_h + 3;
    raster::draw_text(image, x0, label_y, "1/8", ink, scale);
    raster::draw_text(image, x0 + bar_w / 2 - raster::text_width("1", scale) / 2, label_y, "1", ink, scale);
    raster::draw_text(image, x0 + bar_w - raster::text_width("8", scale), label_y, "8", ink, scale);
}

float texel_size_at(const CascadeSet& set, float view_depth) {
    const int i = cascade_at(set, view_depth);
    return i < 0 ? 0.0f : set.cascades[std::size_t(i)].texel_world_size;
}

float texels_per_pixel_at(const CascadeSet& set, const CascadeCamera& camera, int screen_height, float view_depth) {
    const float texel = texel_size_at(set, view_depth);
    if (!(texel > 0.0f) || screen_height <= 0) return 0.0f;
    const float pixel = 2.0f * view_depth * std::tan(glm::radians(camera.fov_y_degrees) * 0.5f) / float(screen_height);
    return pixel / texel;
}

Image cascade_top_view(const CascadeSet& set, const CascadeCamera& camera, glm::vec3 light_direction,
                       const Aabb& scene_bounds, int width, int frame_count) {
    if (width <= 0) return Image{};
    const int row = 13 * text_scale;
    const int drawing = width * 3 / 4;
    const int height = drawing + 16 + legend_lines(set) * row + 12;
    Image image = blank(width, height);
    if (set.count <= 0) return image;

    const CameraAxes axes = camera_axes(camera);
    frame_count = frame_count <= 0 ? set.count : std::min(frame_count, set.count);
    const float far_depth = set.splits[std::size_t(set.count)];
    const auto frustum = frustum_slice_corners(camera, set.splits[0], far_depth);
    const auto framed = frustum_slice_corners(camera, set.splits[0], set.splits[std::size_t(frame_count)]);
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    auto grow = [&](glm::vec3 p) {
        lo = glm::min(lo, glm::vec2(p.x, p.z));
        hi = glm::max(hi, glm::vec2(p.x, p.z));
    };
    for (const glm::vec3& p : framed) grow(p);
    grow(axes.eye);
    for (int i = 0; i < frame_count; ++i) {
        const Cascade& c = set.cascades[std::size_t(i)];
        grow(c.sphere_center + glm::vec3(c.sphere_radius, 0, c.sphere_radius));
        grow(c.sphere_center - glm::vec3(c.sphere_radius, 0, c.sphere_radius));
    }
    // The bounds, but not so far past the frustum that it shrinks to a dot.
    if (!scene_bounds.empty()) {
        const glm::vec2 span = hi - lo;
        lo = glm::max(glm::min(lo, glm::vec2(scene_bounds.min.x, scene_bounds.min.z)), lo - span * 0.25f);
        hi = glm::min(glm::max(hi, glm::vec2(scene_bounds.max.x, scene_bounds.max.z)), hi + span * 0.25f);
    }
    const float margin = 40.0f;
    const glm::vec2 extent = glm::max(hi - lo, glm::vec2(1e-6f));
    const float scale = std::min((float(width) - 2 * margin) / extent.x, (float(drawing) - 2 * margin) / extent.y);
    const glm::vec2 offset = (glm::vec2(width, drawing) - extent * scale) * 0.5f;
    auto px = [&](glm::vec3 p) { return glm::vec2(offset.x + (p.x - lo.x) * scale, offset.y + (p.z - lo.y) * scale); };

    // The light boxes (the part of each within the drawing), dimmed; the bounds dashed.
    for (int i = 0; i < set.count; ++i)
        box_edges(image, light_box_corners(set.cascades[std::size_t(i)]), px, cascade_color(i, 0.45f));
    if (!scene_bounds.empty()) {
        const glm::vec3 a = scene_bounds.min, b = scene_bounds.max;
        const glm::vec3 q[4] = {{a.x, 0, a.z}, {b.x, 0, a.z}, {b.x, 0, b.z}, {a.x, 0, b.z}};
        for (int k = 0; k < 4; ++k) line(image, px(q[k]), px(q[(k + 1) % 4]), bounds_color, 2, 6);
    }
    // Split planes in their cascades' colours, the frustum in white, a label per slice.
    for (int i = 0; i <= set.count; ++i) {
        const auto c = frustum_slice_corners(camera, set.splits[std::size_t(i)], set.splits[std::size_t(i)]);
        const Color color = i == 0 || i == set.count ? ink : cascade_color(i - 1);
        for (int k = 0; k < 4; ++k) line(image, px(c[std::size_t(k)]), px(c[std::size_t((k + 1) % 4)]), color, 2);
    }
    for (int k = 4; k < 8; ++k) line(image, px(axes.eye), px(frustum[std::size_t(k)]), ink);
    for (int i = 0; i < set.count; ++i) {
        const Cascade& c = set.cascades[std::size_t(i)];
        glm::vec2 a = px(axes.eye + axes.forward * c.near), b = px(axes.eye + axes.forward * c.far);
        // Named in the middle of the part of its slice the drawing shows (a framed view cuts the
        // far slices off); a slice outside it, or too thin, gets no label rather than one pinned
        // to the border.
        if (!clip_segment(a, b, glm::vec2(margin), glm::vec2(float(width) - margin, float(drawing) - margin))) continue;
        if (glm::length(b - a) < 18.0f) continue;
        const glm::vec2 m = (a + b) * 0.5f;
        label(image, int(m.x), int(m.y) - 7, format("C%d", i), cascade_color(i), 0.5f);
    }
    const glm::vec2 eye = px(axes.eye);
    label(image, int(eye.x) + 8, int(eye.y) + 6, "camera", ink);
    // The light's direction seen from above, in a corner.
    const glm::vec2 center(float(width) - 80.0f, 70.0f);
    const glm::vec2 dir(light_direction.x, light_direction.z);
    circle(image, center, 44.0f, mix(background, light_color, 0.4f));
    if (glm::length(dir) > 1e-3f * glm::length(light_direction)) {
        const glm::vec2 u = glm::normalize(dir);
        arrow(image, center - u * 36.0f, center + u * 36.0f, light_color);
    } else {
        circle(image, center, 4.0f, light_color);
    }
    label(image, int(center.x), int(center.y) + 52, "light", light_color, 0.5f);
    // A scale bar and the axes.
    const float bar = round_length(float(width) * 0.2f / scale);
    const glm::vec2 bar_start(24.0f, float(drawing) - 24.0f);
    line(image, bar_start, bar_start + glm::vec2(bar * scale, 0.0f), ink, 2);
    label(image, int(bar_start.x), int(bar_start.y) - 24, number(bar) + " world units", ink);
    label(image, 24, 16,
          frame_count < set.count ? format("top view, C0..C%d framed: +X right, -Z up", frame_count - 1)
                                  : std::string("top view: +X right, -Z up"),
          muted);
    line(image, {0.0f, float(drawing)}, {float(width), float(drawing)}, grid);
    draw_legend(image, drawing + 16, set, scene_bounds, light_direction);
    return image;
}

CascadeReport cascade_report(const CascadeReportInput& input) {
    CascadeReport report;
    if (!input.settings.validate().empty() || !input.camera.validate().empty()) return report;
    report.set = compute_cascades(input.settings, input.camera, input.light_direction, input.scene_bounds);
    if (report.set.count <= 0) return report;
    const bool split_given = input.settings.use_split_override;
    std::string chosen = split_given ? "splits as given"
                                     : format("lambda %s", number(input.settings.lambda).c_str()) +
                                           (input.settings.depth_fit ? ", depth-fitted" : "");
    report.curves.push_back({chosen + " (chosen)", report.set});
    for (float lambda : {0.0f, 1.0f}) {
        CascadeSettings s = input.settings;
        s.use_split_override = false;
        s.depth_fit = false;
        s.lambda = lambda;
        report.curves.push_back({lambda == 0.0f ? "lambda 0 (uniform)" : "lambda 1 (logarithmic)",
                                 compute_cascades(s, input.camera, input.light_direction, input.scene_bounds)});
    }
    // With bounds, the depth-fitted split of the same lambda (or the plain one when that is chosen).
    if (!input.scene_bounds.empty() && !split_given) {
        CascadeSettings s = input.settings;
        s.depth_fit = !input.settings.depth_fit;
        report.curves.push_back({format("lambda %s, %s", number(s.lambda).c_str(),
                                        s.depth_fit ? "depth-fitted" : "camera near..far"),
                                 compute_cascades(s, input.camera, input.light_direction, input.scene_bounds)});
    }

    const int width = 900;
    report.top_view = cascade_top_view(report.set, input.camera, input.light_direction, input.scene_bounds, width);
    report.side_view = side_view(report.set, input.camera, input.light_direction, input.scene_bounds, width, report.set.count);
    // The near cascades are small beside the far ones: framed on their own too.
    if (report.set.count > 2) {
        report.top_view_near = cascade_top_view(report.set, input.camera, input.light_direction, input.scene_bounds, width, 2);
        report.side_view_near = side_view(report.set, input.camera, input.light_direction, input.scene_bounds, width, 2);
    }
    report.texel_plot = plot_image(
        report, input.camera, width, "texel size (world units per shadow texel, log scale)",
        [](const CascadeSet& set, float d) { return double(texel_size_at(set, d)); }, false);
    report.aliasing_plot = plot_image(
        report, input.camera, width,
        format("shadow texels per screen pixel (%d px high, log scale)", input.screen_height),
        [&](const CascadeSet& set, float d) {
            return double(texels_per_pixel_at(set, input.camera, input.screen_height, d));
        },
        true);
    report.json = cascades_json(report.set);

    // The page.
    auto escape = [](const std::string& s) {
        std::string out;
        for (char c : s) {
            if (c == '<') out += "&lt;";
            else if (c == '>') out += "&gt;";
            else if (c == '&') out += "&amp;";
            else out += c;
        }
        return out;
    };
    const CascadeSet& set = report.set;
    const Cascade& first = set.cascades[0];
    const Cascade& last = set.cascades[std::size_t(set.count - 1)];
    std::string h;
    h += "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>sinew cascades report</title>\n<style>\n"
         "body{background:#18181c;color:#e8e8e8;font:15px/1.45 sans-serif;margin:24px;max-width:1200px}\n"
         "h1{font-size:22px;margin:0 0 4px}h2{font-size:17px;margin:28px 0 8px}code,pre{font-family:monospace}\n"
         ".sub{color:#9a9aa2}table{border-collapse:collapse;margin:8px 0}\n"
         "td,th{border-bottom:1px solid #333;padding:4px 12px;text-align:right}th{color:#bbb;font-weight:600}\n"
         "td:first-child,th:first-child{text-align:left}.sw{display:inline-block;width:14px;height:14px;"
         "vertical-align:-2px;margin-right:6px}\n"
         "img{max-width:100%;border:1px solid #333;display:block;margin:6px 0}\n"
         "pre{background:#101014;padding:10px;overflow-x:auto;white-space:pre-wrap;word-break:break-all;font-size:12px}\n"
         "</style></head><body>\n";
    h += "<h1>Cascaded shadow split</h1>\n<div class=\"sub\">" + escape(input.title) + "</div>\n";
    h += format("<p><b>%d cascades</b> of %d&times;%d texels, %s, over view depth %s .. %s (fov %s&deg;, aspect %s). "
                "Texels are <b>%s</b> world units in the nearest cascade and <b>%s</b> in the farthest (%s&times;); "
                "at %d pixels high the nearest cascade gives %s shadow texels per screen pixel at its far end.</p>\n",
                set.count, set.resolution, set.resolution, escape(chosen).c_str(), number(set.splits[0]).c_str(),
                number(set.splits[std::size_t(set.count)]).c_str(), number(input.camera.fov_y_degrees).c_str(),
                number(input.camera.aspect).c_str(), number(first.texel_world_size).c_str(),
                number(last.texel_world_size).c_str(), number(last.texel_world_size / first.texel_world_size).c_str(),
                input.screen_height,
                number(texels_per_pixel_at(set, input.camera, input.screen_height, first.far * 0.999f)).c_str());
    h += "<table><tr><th>cascade</th><th>near</th><th>far</th><th>fitted from</th><th>texel (world)</th>"
         "<th>sphere radius</th><th>texels/pixel at near</th><th>at far</th></tr>\n";
    for (int i = 0; i < set.count; ++i) {
        const Cascade& c = set.cascades[std::size_t(i)];
        const Color col = cascade_color(i);
        h += format("<tr><td><span class=\"sw\" style=\"background:rgb(%d,%d,%d)\"></span>C%d</td>", col.r, col.g, col.b,
                    i);
        for (float v : {c.near, c.far, c.fit_near, c.texel_world_size, c.sphere_radius})
            h += "<td>" + number(v) + "</td>";
        h += "<td>" + number(texels_per_pixel_at(set, input.camera, input.screen_height, c.near)) + "</td><td>" +
             number(texels_per_pixel_at(set, input.camera, input.screen_height, c.far * 0.999f)) + "</td></tr>\n";
    }
    h += "</table>\n";
    if (report.curves.size() > 3) {
        const ReportCurve& alt = report.curves[3];
        const CascadeSet& fitted = input.settings.depth_fit ? set : alt.set;
        const CascadeSet& plain = input.settings.depth_fit ? alt.set : set;
        h += format("<p>Depth-fitted (the scene bounds cut to the frustum: view depth %s .. %s) against the camera's "
                    "near..far at the same lambda: the nearest cascade's texel is %s vs %s world units (%s&times; the "
                    "density).</p>\n",
                    number(fitted.splits[0]).c_str(), number(fitted.splits[std::size_t(fitted.count)]).c_str(),
                    number(fitted.cascades[0].texel_world_size).c_str(), number(plain.cascades[0].texel_world_size).c_str(),
                    number(plain.cascades[0].texel_world_size / fitted.cascades[0].texel_world_size).c_str());
    }
    const bool near_views = !report.top_view_near.empty();
    h += std::string("<h2>Top view</h2>\n<img src=\"") + report_top_view + "\" alt=\"top view of the cascades\">\n";
    if (near_views)
        h += std::string("<h2>Top view, the near cascades framed</h2>\n<img src=\"") + report_top_view_near +
             "\" alt=\"top view of cascades 0 and 1\">\n";
    h += std::string("<h2>Side view</h2>\n<img src=\"") + report_side_view +
         "\" alt=\"side view along the camera's forward axis\">\n";
    if (near_views)
        h += std::string("<h2>Side view, the near cascades framed</h2>\n<img src=\"") + report_side_view_near +
             "\" alt=\"side view of cascades 0 and 1\">\n";
    h += std::string("<h2>Texel size against distance</h2>\n<img src=\"") + report_texel_plot +
         "\" alt=\"texel size plot\">\n<h2>Screen-space aliasing</h2>\n<img src=\"" + report_aliasing_plot +
         "\" alt=\"shadow texels per pixel plot\">\n";
    h += std::string("<h2>JSON</h2>\n<p><a style=\"color:#9cf\" href=\"") + report_json + "\">" + report_json +
         "</a></p>\n<pre>" + escape(report.json) + "</pre>\n</body></html>\n";
    report.html = std::move(h);
    return report;
}

}  // namespace sinew::shadows
