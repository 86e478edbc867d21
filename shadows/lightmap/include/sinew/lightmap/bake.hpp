#pragma once
// The bake: for every texel of the atlas that a chart covers, its world point and normal, one
// shadow ray per light through the BVH of every mesh, and Lambert's term (cos theta, times
// 1/r^2 for point lights); optionally ambient occlusion from cosine-weighted hemisphere rays;
// then dilation of each chart into its gutter so bilinear filtering never reads an unset texel.
//
// Optionally one bounce of indirect light, a second pass over the dilated direct light.
// Threads take rows of the atlas; each texel's result depends only on the scene, the settings
// and its own index (the AO and bounce patterns are seeded per texel), so the same scene bakes
// to the same bytes with any thread count.
#include <sinew/lightmap/atlas.hpp>
#include <sinew/lightmap/scene.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace sinew::lightmap {

struct BakeSettings {
    AtlasSettings atlas;
    int threads = 0;  // 0: std::thread::hardware_concurrency()
    // Ambient occlusion: ao_samples rays per texel (rounded up to a square, stratified); 0 is
    // none (AO 1 everywhere). Hits farther than ao_distance do not occlude.
    int ao_samples = 0;
    float ao_distance = 1e30f;
    // Added to the direct light times AO, standing for the sky.
    glm::vec3 ambient{0.0f};
    // One bounce of indirect light: bounce_samples cosine-weighted rays a texel (rounded up to a
    // square, stratified) whose first hit on a receiving mesh's front gives back its albedo
    // times the direct irradiance baked there; 0 is none.
    int bounce_samples = 0;
    // Shadow rays start this far along the normal (world units), past the surface's own plane.
    float ray_offset = 1e-3f;
    // Called on the calling thread with the fraction done, 0..1, about every row.
    std::function<void(float)> progress;
};

struct BakeStats {
    std::uint64_t texels = 0;  // covered texels baked
    std::uint64_t shadow_rays = 0;
    std::uint64_t ao_rays = 0;
    std::uint64_t bounce_rays = 0;
    double seconds = 0.0;  // the texel passes and dilation, without the atlas and the BVH build
    int threads = 1;
};

struct Lightmap {
    Atlas atlas;
    // width * height, row 0 first; gutters dilated, texels outside every chart 0.
    std::vector<glm::vec3> light;        // direct (shadowed) + ambient * ao + indirect
    std::vector<glm::vec3> direct;       // direct irradiance alone
    std::vector<glm::vec3> indirect;     // the bounce (0 without bounce_samples)
    std::vector<float> ao;               // 1 open, 0 enclosed
    std::vector<float> sun_visibility;   // of the first directional light: 1 lit, 0 shadowed
    std::vector<std::uint8_t> covered;   // 1 where a chart's face is, 0 gutter and empty
    BakeStats stats;

    int width() const { return atlas.width; }
    int height() const { return atlas.height; }
    std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(atlas.width) + std::size_t(x); }
    // Bilinear lookup of `light` at a UV (as a GL_LINEAR, clamp-to-edge texture would).
    glm::vec3 sample(glm::vec2 uv) const;
};

// The demo's bake (demo_scene()): 8 texels a unit, 64 AO rays a texel out to 4 units, a bluish
// sky ambient, one bounce from 64 rays a texel.
BakeSettings demo_bake_settings();

// scene_hash with every setting that changes the result (not threads, not progress): the key
// of a cached map.
std::uint64_t bake_hash(const Scene& scene, const BakeSettings& settings);

// Throws sinew::Error on bad input (see validate and build_atlas).
Lightmap bake(const Scene& scene, const BakeSettings& settings);

}  // namespace sinew::lightmap
