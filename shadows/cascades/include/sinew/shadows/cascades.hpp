#pragma once
// Cascaded (parallel-split) shadow map fitting: GL-free (sinew::cascades links no GL, EGL,
// window or image library, so a game on Vulkan or Direct3D can use it), allocation-free, no
// throwing per frame.
//
// camera + light direction + scene bounds --compute_cascades--> CascadeSet (splits, and per
// cascade its light view, orthographic projection, texel size, culling box).
//
// Conventions: right-handed world, the camera looks down -Z of its view space, view depth is the
// positive distance along the camera's forward axis (-view.z). Light space is the light view's
// space: the light looks down its -Z, so larger z is nearer the light. Projections are GL clip
// space (depth -1..1).
#include <sinew/animation/bounds.hpp>

#include <glm/glm.hpp>

#include <array>
#include <span>
#include <string>

namespace sinew::shadows {

inline constexpr int max_cascades = 8;

using animation::Aabb;

// The camera whose view the cascades cover: its view matrix and perspective parameters.
struct CascadeCamera {
    glm::mat4 view{1.0f};  // world -> view
    float fov_y_degrees = 60.0f;
    float aspect = 16.0f / 9.0f;
    float near_plane = 0.1f;
    float far_plane = 100.0f;

    // Empty when usable: near > 0, far > near and finite, fov in (0, 180), aspect > 0, a
    // finite, invertible view (a camera on its target, or with up along its view, is not).
    std::string validate() const;
};

struct CascadeSettings {
    int count = 4;          // 1..max_cascades
    float lambda = 0.75f;   // practical scheme: 1 logarithmic, 0 uniform
    int resolution = 2048;  // shadow-map texels per side
    // On: a bounding sphere of each slice (size constant under camera rotation) and the
    // projection snapped to whole texels (no swimming under translation). Off: a tight fit to
    // the slice's corners in light space, no snapping; sharper, but it shimmers.
    bool stable = true;
    // Fraction (0..0.5) of each cascade's depth range, at its far end, over which the lit pass
    // blends into the next cascade. The next cascade is fitted to cover that band too.
    float blend_band = 0.1f;
    // When use_split_override, splits[0..count] are the view depths used instead of the
    // practical scheme (strictly increasing, splits[0] > 0); the camera's near/far are ignored.
    bool use_split_override = false;
    std::array<float, max_cascades + 1> split_override{};
    // Depth-fitted splits (in the spirit of sample distribution shadow maps): the practical
    // scheme over the view depths the scene bounds actually cover this frame (the bounds cut to
    // the camera frustum, view_depth_range) instead of the camera's near..far. Needs scene
    // bounds (compute_cascades gives count 0 without them); ignored with use_split_override.
    // The range is widened to a grid of eighth octaves (2^(k/8)), so sub-texel camera moves
    // leave the splits unchanged and the shadows do not swim.
    bool depth_fit = false;
    // Cascades 1.. fitted to a sphere this fraction larger (stable fitting; 0..1), so that a map
    // kept from an earlier frame still holds its slice after the camera moved by up to that
    // much of the radius (renderer::ShadowSettings::cache_interval). Their texels grow by it.
    float far_margin = 0.0f;

    // Empty when usable, else one line saying what is wrong ("cascades: count 9 is outside 1..8").
    std::string validate() const;
};

struct Cascade {
    float near = 0, far = 0;  // the cascade's own view-depth range (splits[i], splits[i + 1])
    float fit_near = 0;       // the slice the projection covers starts here (blend band included)
    std::array<glm::vec3, 8> corners{};  // fitted slice corners, world: near 4 then far 4
    glm::vec3 sphere_center{0.0f};       // bounding sphere of the fitted slice (world)
    float sphere_radius = 0;
    glm::mat4 light_view{1.0f};
    glm::mat4 light_projection{1.0f};
    glm::mat4 light_view_proj{1.0f};
    // The light box in light-view space: x, y = the projection's extents, z = -far .. -near.
    glm::vec3 box_min{0.0f}, box_max{0.0f};
    // Where in light-view x, y the pixels that read this cascade can lie: the fitted slice cut
    // to the scene bounds, widened by receiver_margin_texels. A caster whose light-view x, y
    // misses this rectangle cannot shadow any of them (the light is orthographic), so it is
    // culled. Empty (min > max) when the slice holds no part of the scene.
    glm::vec2 receiver_min{0.0f}, receiver_max{0.0f};
    float texel_world_size = 0;  // world units per shadow-map texel (the larger side if not square)
};

// The light box's 8 corners in world space; corner i takes box_max where bit 0, 1, 2 of i is
// set for x, y, z, else box_min (so an edge joins corners that differ in one bit).
std::array<glm::vec3, 8> light_box_corners(const Cascade& cascade);

// Texels around a cascade's receivers that culling keeps. A lookup reads within 1 + PCF radius
// + normal offset texels of its receiver: the hardware 2x2 tap, a radius up to 5
// (max_pcf_radius) and a normal offset up to 10 texels stay inside.
inline constexpr float receiver_margin_texels = 16.0f;

struct CascadeSet {
    int count = 0;
    int resolution = 0;
    float blend_band = 0;
    glm::vec3 light_direction{0, -1, 0};  // normalised, pointing from the light into the scene
    // World -> light space, the rotation light_rotation(light_direction): every cascade's
    // light_view is this followed by a translation.
    glm::mat4 light_space{1.0f};
    std::array<float, max_cascades + 1> splits{};
    std::array<Cascade, max_cascades> cascades{};

    std::span<const Cascade> active() const { return {cascades.data(), std::size_t(count)}; }
    std::span<const float> split_distances() const { return {splits.data(), std::size_t(count) + 1}; }
};

// The view depths (min, max) of the scene bounds cut to the camera frustum between its near
// and far planes: the depth range a frame can hold receivers in. False when the bounds are empty
// or miss the frustum (lo, hi untouched).
bool view_depth_range(const CascadeCamera& camera, const Aabb& scene_bounds, float& lo, float& hi);

// C_i = lambda n (f/n)^(i/m) + (1 - lambda)(n + (f - n) i/m), i = 0..m; out.size() == m + 1.
void practical_splits(float near_plane, float far_plane, float lambda, std::span<float> out);

// A light direction normalised; straight down (0, -1, 0) when it is zero or not finite. Every
// light here (cascades, directional_light, spot_light) goes through it, so what a CascadeSet or
// LightMatrices stores is the direction its matrices were built from.
glm::vec3 unit_light_direction(glm::vec3 direction);

// The bounds, or empty bounds (none) when they are not finite.
Aabb usable_bounds(const Aabb& bounds);

// The rotation-only light view looking along unit_light_direction(direction) (up chosen from
// it alone, so the light space does not depend on the camera).
glm::mat4 light_rotation(glm::vec3 light_direction);

// World-space corners of the camera frustum between view depths near_depth and far_depth:
// near plane (-x-y, +x-y, +x+y, -x+y), then the far plane in the same order.
std::array<glm::vec3, 8> frustum_slice_corners(const CascadeCamera& camera, float near_depth, float far_depth);

// Fits every cascade. scene_bounds (world) holds every caster and every receiver: each light box
// reaches toward the light far enough to include the casters, so one outside a slice still
// shadows it, and culling cuts each slice to the bounds (the sky and the ground's underside
// receive nothing). Empty (or not finite) bounds: no cut. Call validate() on the settings
// first; invalid settings or camera give count 0, and so do depth-fitted settings without
// bounds. Bounds that miss the frustum leave depth-fitted splits on the camera's near..far.
CascadeSet compute_cascades(const CascadeSettings& settings, const CascadeCamera& camera, glm::vec3 light_direction,
                            const Aabb& scene_bounds = {});

// Can a caster with this world AABB shadow anything that reads the cascade: does it touch the
// light box, within the receivers' rectangle in x, y (for culling casters per cascade)?
bool cascade_touches(const Cascade& cascade, const Aabb& world_box);
// Bit i set when the world box touches cascade i: draw that caster into those layers only.
unsigned cascade_mask(const CascadeSet& set, const Aabb& world_box);

// Where a world point falls in a cascade's map: x, y in texels (0..resolution), z depth 0..1.
glm::vec3 shadow_texel_position(const Cascade& cascade, int resolution, glm::vec3 world);

}  // namespace sinew::shadows
