#pragma once
// What the cascades are, for people and programs: text, JSON and a top-down diagram. GL-free.
#include <sinew/raster/image.hpp>
#include <sinew/shadows/cascades.hpp>

#include <string>
#include <vector>

namespace sinew::shadows {

// {"splits": [...], "cascades": [{"near": n, "far": f, "texel_world_size": t,
//   "light_view_proj": [16 numbers, column-major]}, ...]} on one line, numbers with %.9g.
std::string cascades_json(const CascadeSet& set);

// Splits, then per cascade its range, texel size, sphere and light view-proj (rows).
std::string cascades_text(const CascadeSet& set);

// Top-down (world XZ, -Z up the image, +X right): the camera frustum in white, each split plane
// and each cascade's light box (its 12 edges projected onto XZ) in the cascade's colour. A size
// that is not positive gives an empty image.
raster::Image cascade_diagram(const CascadeSet& set, const CascadeCamera& camera, int width, int height);

}  // namespace sinew::shadows

namespace sinew::shadows {

// ---- The split report (sinew cascades --report) --------------------------------------------
// What a person tuning the cascades reads at a glance: a labelled top-down view, a side view
// along the camera's forward axis, texel size and screen-space aliasing against view distance
// for the chosen split beside the uniform (lambda 0) and logarithmic (lambda 1) ones, and the
// JSON. GL-free and file-free: the caller writes the files (the command through OpenImageIO).

struct CascadeReportInput {
    CascadeSettings settings;
    CascadeCamera camera;
    glm::vec3 light_direction{0.0f, -1.0f, 0.0f};
    Aabb scene_bounds{};        // drawn, and used by the fitting, when not empty
    int screen_height = 720;    // pixels the vertical field of view spans (the aliasing plot)
    std::string title;          // the page's heading (what was asked, say the command line)
};

// One curve of the plots: a split scheme's cascades.
struct ReportCurve {
    std::string label;  // "lambda 0.9 (chosen)", "lambda 0 (uniform)", ...
    CascadeSet set;
};

struct CascadeReport {
    CascadeSet set;                   // the chosen settings' cascades
    std::vector<ReportCurve> curves;  // the chosen first, then lambda 0, lambda 1 (and depth-fitted)
    raster::Image top_view, side_view, texel_plot, aliasing_plot;
    // With more than 2 cascades, the views again framed on cascades 0 and 1 (else empty).
    raster::Image top_view_near, side_view_near;
    std::string json;  // cascades_json(set)
    std::string html;  // the page; refers to the files below by name
};

// The files the page refers to, in DIR.
inline constexpr const char* report_page = "index.html";
inline constexpr const char* report_top_view = "top_view.png";
inline constexpr const char* report_side_view = "side_view.png";
inline constexpr const char* report_top_view_near = "top_view_near.png";
inline constexpr const char* report_side_view_near = "side_view_near.png";
inline constexpr const char* report_texel_plot = "texel_size.png";
inline constexpr const char* report_aliasing_plot = "aliasing.png";
inline constexpr const char* report_json = "cascades.json";

// Validate the input first (settings, camera; depth-fitted settings need bounds): invalid input
// gives an empty report (set.count 0).
CascadeReport cascade_report(const CascadeReportInput& input);

// World units per shadow texel where a pixel at this view depth reads the set (its cascade's
// texel size; 0 outside splits[0]..splits[count]).
float texel_size_at(const CascadeSet& set, float view_depth);
// Shadow texels per screen pixel at this view depth, for a surface facing the camera: one
// pixel's world size there (2 d tan(fov/2) / screen_height) over the texel size. Above 1 the map
// is finer than the screen can show; below 1 one texel spans several pixels (blocky edges).
float texels_per_pixel_at(const CascadeSet& set, const CascadeCamera& camera, int screen_height, float view_depth);

// The texel-density view's colours (sinew render --show texel-density, shaders/lit.frag's
// SINEW_SHOW_TEXEL_DENSITY has the same ramp): shadow texels per screen pixel on a log2 scale,
// red at 1/8 and below (one texel spans many pixels: blocky), green at 1, blue at 8 and above
// (more texels than the screen shows: resolution spent for nothing).
glm::vec3 texel_density_color(float texels_per_pixel);
// The ramp with its labels, in the top-left corner of a frame.
void draw_texel_density_legend(raster::Image& image);

// The labelled top-down view alone (sinew cascades --diagram): legend, frustum, light, bounds;
// framed on cascades 0..frame_count-1 (0: all of them). A width that is not positive gives an
// empty image.
raster::Image cascade_top_view(const CascadeSet& set, const CascadeCamera& camera, glm::vec3 light_direction,
                               const Aabb& scene_bounds, int width, int frame_count = 0);

}  // namespace sinew::shadows
