#include <sinew/lightmap/bake.hpp>
#include <sinew/lightmap/bvh.hpp>

#include <sinew/animation/error.hpp>

#include <algorithm>
#include <span>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace sinew::lightmap {

glm::vec3 Lightmap::sample(glm::vec2 uv) const {
    if (light.empty() || light.size() != std::size_t(width()) * std::size_t(height())) return glm::vec3(0.0f);
    const float fx = uv.x * float(width()) - 0.5f, fy = uv.y * float(height()) - 0.5f;
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const float ax = fx - float(x0), ay = fy - float(y0);
    const auto at = [&](int x, int y) {
        return light[index(std::clamp(x, 0, width() - 1), std::clamp(y, 0, height() - 1))];
    };
    return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), ax), glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), ax), ay);
}

namespace {

// Where a texel's sample lies: its centre on the face, or for a texel the face only touches,
// the nearest point of the face (so the sample is on the surface, not off its edge).
struct TexelSample {
    glm::vec3 point{0.0f};
    glm::vec3 normal{0.0f};
};

// The nearest point of a 2D triangle to p.
glm::vec2 closest_on_triangle(glm::vec2 p, glm::vec2 a, glm::vec2 b, glm::vec2 c) {
    const auto cross = [](glm::vec2 u, glm::vec2 v) { return u.x * v.y - u.y * v.x; };
    const float area = cross(b - a, c - a);
    const float w0 = cross(b - p, c - p) / area, w1 = cross(c - p, a - p) / area, w2 = cross(a - p, b - p) / area;
    if (w0 >= 0.0f && w1 >= 0.0f && w2 >= 0.0f) return p;
    const auto on_segment = [](glm::vec2 p, glm::vec2 a, glm::vec2 b) {
        const glm::vec2 d = b - a;
        const float t = std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0f, 1.0f);
        return a + t * d;
    };
    glm::vec2 best = on_segment(p, a, b);
    for (const glm::vec2 q : {on_segment(p, b, c), on_segment(p, c, a)})
        if (glm::dot(q - p, q - p) < glm::dot(best - p, best - p)) best = q;
    return best;
}

// A small counter-based generator (splitmix64), so a texel's AO pattern is a function of its
// index alone.
struct Random {
    std::uint64_t state;
    float next() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return float(z >> 40) * (1.0f / 16777216.0f);
    }
};

}  // namespace

BakeSettings demo_bake_settings() {
    BakeSettings s;
    s.atlas.texels_per_unit = 8.0f;
    s.ao_samples = 64;
    s.ao_distance = 4.0f;
    s.ambient = glm::vec3(0.22f, 0.25f, 0.3f);
    s.bounce_samples = 64;
    return s;
}

std::uint64_t bake_hash(const Scene& scene, const BakeSettings& settings) {
    std::uint64_t h = scene_hash(scene);
    const auto add = [&h](const void* data, std::size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
    };
    add(&settings.atlas.texels_per_unit, sizeof(float));
    add(&settings.atlas.gutter, sizeof(int));
    add(&settings.ao_samples, sizeof(int));
    add(&settings.ao_distance, sizeof(float));
    add(&settings.ambient, sizeof(glm::vec3));
    add(&settings.ray_offset, sizeof(float));
    add(&settings.bounce_samples, sizeof(int));
    return h;
}

Lightmap bake(const Scene& scene, const BakeSettings& settings) {
    if (settings.threads < 0) throw Error("lightmap: thread count " + std::to_string(settings.threads) + " is negative");
    if (settings.ao_samples < 0) throw Error("lightmap: AO sample count " + std::to_string(settings.ao_samples) + " is negative");
    if (!(settings.ao_distance > 0.0f)) throw Error("lightmap: AO distance must be positive");
    if (!std::isfinite(settings.ray_offset) || settings.ray_offset < 0.0f) throw Error("lightmap: ray offset must be finite and non-negative");
    if (settings.bounce_samples < 0) throw Error("lightmap: bounce sample count " + std::to_string(settings.bounce_samples) + " is negative");
    for (int c = 0; c < 3; ++c)
        if (!std::isfinite(settings.ambient[c]) || settings.ambient[c] < 0.0f)
            throw Error("lightmap: ambient light must be finite and non-negative");
    Lightmap map;
    map.atlas = build_atlas(scene, settings.atlas);
    const int W = map.atlas.width, H = map.atlas.height;
    const std::size_t texels = std::size_t(W) * std::size_t(H);
    map.light.assign(texels, glm::vec3(0.0f));
    map.direct.assign(texels, glm::vec3(0.0f));
    map.ao.assign(texels, 1.0f);
    map.sun_visibility.assign(texels, 1.0f);
    map.covered.assign(texels, 0);

    std::vector<Triangle> triangles;
    for (const auto& mesh : scene.meshes)
        for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t)
            triangles.push_back({mesh.positions[mesh.indices[3 * t]], mesh.positions[mesh.indices[3 * t + 1]],
                                 mesh.positions[mesh.indices[3 * t + 2]]});
    const Bvh bvh(triangles);

    // Where each texel samples the surface: every chart triangle marks the texels whose centre
    // lies within half a texel's diagonal of it (inside: distance 0).
    std::vector<TexelSample> samples(texels);
    {
        std::vector<float> distance(texels, std::numeric_limits<float>::infinity());
        constexpr float touch = 0.7072f;
        for (const Chart& chart : map.atlas.charts) {
            const Mesh& mesh = scene.meshes[chart.mesh];
            for (const std::uint32_t t : chart.triangles) {
                glm::vec2 c[3];
                for (int k = 0; k < 3; ++k) c[k] = chart.texel_coordinates(mesh.positions[mesh.indices[3 * t + std::uint32_t(k)]]);
                const glm::vec2 lo = glm::min(c[0], glm::min(c[1], c[2])), hi = glm::max(c[0], glm::max(c[1], c[2]));
                const int i0 = std::max(0, int(std::floor(lo.x - 1.0f))), i1 = std::min(chart.width - 1, int(std::ceil(hi.x + 1.0f)));
                const int j0 = std::max(0, int(std::floor(lo.y - 1.0f))), j1 = std::min(chart.height - 1, int(std::ceil(hi.y + 1.0f)));
                for (int j = j0; j <= j1; ++j)
                    for (int i = i0; i <= i1; ++i) {
                        const glm::vec2 centre(float(i) + 0.5f, float(j) + 0.5f);
                        const glm::vec2 q = closest_on_triangle(centre, c[0], c[1], c[2]);
                        const float d = glm::length(q - centre);
                        const std::size_t at = map.index(chart.x + i, chart.y + j);
                        if (d > touch || d >= distance[at]) continue;
                        distance[at] = d;
                        samples[at] = {chart.point(q.x, q.y), chart.normal};
                        map.covered[at] = 1;
                    }
            }
        }
    }

    const int threads = settings.threads > 0 ? settings.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    const int strata = settings.ao_samples > 0 ? int(std::ceil(std::sqrt(double(settings.ao_samples)))) : 0;
    const int bounce_strata = settings.bounce_samples > 0 ? int(std::ceil(std::sqrt(double(settings.bounce_samples)))) : 0;
    std::vector<std::uint64_t> shadow_rays(std::size_t(threads), 0), ao_rays(std::size_t(threads), 0),
        bounce_rays(std::size_t(threads), 0), baked(std::size_t(threads), 0);

    // Stratified cosine-weighted directions about n (Malley: a point on the disc, lifted), a
    // pattern seeded by the texel and the use alone.
    const auto for_each_direction = [](glm::vec3 n, int strata, std::uint64_t seed, auto&& f) {
        const glm::vec3 helper = std::fabs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
        const glm::vec3 t = glm::normalize(glm::cross(helper, n)), b = glm::cross(n, t);
        Random random{seed};
        for (int i = 0; i < strata; ++i)
            for (int j = 0; j < strata; ++j) {
                const float u1 = (float(i) + random.next()) / float(strata);
                const float u2 = (float(j) + random.next()) / float(strata);
                const float r = std::sqrt(u1), phi = 6.2831853f * u2;
                f(t * (r * std::cos(phi)) + b * (r * std::sin(phi)) + n * std::sqrt(std::max(0.0f, 1.0f - u1)));
            }
    };

    const float half_texel = 0.5f / map.atlas.settings.texels_per_unit;
    const auto direct_texel = [&](std::size_t at, int worker) {
        const TexelSample& s = samples[at];
        const glm::vec3 n = s.normal;
        const glm::vec3 origin = s.point + n * settings.ray_offset;
        glm::vec3 direct(0.0f);
        for (std::size_t l = 0; l < scene.suns.size(); ++l) {
            const glm::vec3 to_light = -glm::normalize(scene.suns[l].direction);
            const float cosine = glm::dot(n, to_light);
            bool lit = false;
            if (cosine > 0.0f) {
                ++shadow_rays[std::size_t(worker)];
                lit = !bvh.occluded(origin, to_light, std::numeric_limits<float>::infinity());
                if (lit) direct += scene.suns[l].irradiance * cosine;
            }
            if (l == 0) map.sun_visibility[at] = lit ? 1.0f : 0.0f;
        }
        for (const auto& light : scene.points) {
            const glm::vec3 d = light.position - s.point;
            // No closer than half a texel: a texel is an area, and a light on the surface
            // would be 1 / 0 at its centre.
            const float r2 = std::max(glm::dot(d, d), half_texel * half_texel);
            const float cosine = glm::dot(n, d) / std::sqrt(r2);
            if (!(cosine > 0.0f)) continue;
            ++shadow_rays[std::size_t(worker)];
            // Direction unnormalised: t = 1 is the light.
            if (!bvh.occluded(origin, light.position - origin, 1.0f - 1e-5f)) direct += light.intensity * (cosine / r2);
        }
        float ao = 1.0f;
        if (strata > 0) {
            int open = 0;
            for_each_direction(n, strata, std::uint64_t(at) * 0x2545f4914f6cdd1dull + 1,
                               [&](glm::vec3 dir) { open += !bvh.occluded(origin, dir, settings.ao_distance); });
            ao_rays[std::size_t(worker)] += std::uint64_t(strata) * std::uint64_t(strata);
            ao = float(open) / float(strata * strata);
        }
        map.direct[at] = direct;
        map.ao[at] = ao;
        ++baked[std::size_t(worker)];
    };

    // One bounce: a cosine-weighted ray's first hit on a receiving front face gives back its
    // albedo times the direct irradiance baked there (a Lambertian surface's radiance is
    // albedo E / pi and the cosine-weighted estimate of E = integral L cos is pi times the
    // mean radiance), so E_indirect = mean(albedo * E_direct(hit)). Misses are the sky, which
    // the ambient term stands for.
    std::vector<std::uint32_t> first_triangle(scene.meshes.size() + 1, 0);
    for (std::size_t m = 0; m < scene.meshes.size(); ++m)
        first_triangle[m + 1] = first_triangle[m] + std::uint32_t(scene.meshes[m].indices.size() / 3);
    const auto direct_at = [&](float x, float y) {
        const int x0 = int(std::floor(x - 0.5f)), y0 = int(std::floor(y - 0.5f));
        const float ax = x - 0.5f - float(x0), ay = y - 0.5f - float(y0);
        const auto at = [&](int i, int j) { return map.direct[map.index(std::clamp(i, 0, W - 1), std::clamp(j, 0, H - 1))]; };
        return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), ax), glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), ax), ay);
    };
    const auto bounce_texel = [&](std::size_t at, int worker) {
        const TexelSample& s = samples[at];
        const glm::vec3 origin = s.point + s.normal * settings.ray_offset;
        glm::vec3 sum(0.0f);
        for_each_direction(s.normal, bounce_strata, std::uint64_t(at) * 0x9e3779b97f4a7c15ull + 7, [&](glm::vec3 dir) {
            const auto hit = bvh.closest(origin, dir);
            if (!hit || hit->back_face) return;
            const auto m = std::size_t(std::upper_bound(first_triangle.begin(), first_triangle.end(), hit->triangle) - first_triangle.begin()) - 1;
            if (!scene.meshes[m].receives) return;
            const Chart& chart = map.atlas.charts[map.atlas.triangle_chart[m][hit->triangle - first_triangle[m]]];
            const glm::vec2 st = glm::clamp(chart.texel_coordinates(origin + dir * hit->t), glm::vec2(0.0f),
                                            glm::vec2(float(chart.width), float(chart.height)));
            sum += scene.meshes[m].albedo * direct_at(float(chart.x) + st.x, float(chart.y) + st.y);
        });
        bounce_rays[std::size_t(worker)] += std::uint64_t(bounce_strata) * std::uint64_t(bounce_strata);
        map.indirect[at] = sum / float(bounce_strata * bounce_strata);
    };

    // Rows to threads; each texel writes only its own slot, so the order does not matter.
    const int passes = bounce_strata > 0 ? 2 : 1;
    const auto run_pass = [&](int pass, auto&& texel) {
        std::atomic<int> next_row{0}, rows_done{0};
        const auto work = [&](int worker) {
            for (int row; (row = next_row.fetch_add(1)) < H;) {
                for (int x = 0; x < W; ++x) {
                    const std::size_t at = map.index(x, row);
                    if (map.covered[at]) texel(at, worker);
                }
                const int done = rows_done.fetch_add(1) + 1;
                if (worker == 0 && settings.progress) settings.progress((float(pass) + float(done) / float(H)) / float(passes));
            }
        };
        std::vector<std::jthread> pool;
        for (int i = 1; i < threads; ++i) pool.emplace_back(work, i);
        work(0);
    };

    // Dilation, chart by chart within its rectangle and gutter: each pass gives every unset
    // texel the mean of its set edge neighbours (corners: of its set diagonal ones), so the
    // gutter beside an edge texel is that texel's exact copy and bilinear lookups on the edge
    // read the face's own light.
    std::vector<std::uint8_t> in_chart;
    const auto dilate = [&](auto&& copy_mean) {
        std::vector<std::uint8_t> set(map.covered);
        std::vector<std::size_t> next;  // the texels a pass sets, marked after it: the chart's work, not the atlas's
        const int g = map.atlas.settings.gutter;
        int from[8];
        for (const Chart& chart : map.atlas.charts) {
            const int x0 = chart.x - g, y0 = chart.y - g, x1 = chart.x + chart.width + g, y1 = chart.y + chart.height + g;
            // At most a gutter's width of passes: every texel a bilinear lookup on a face can
            // read is within that of a texel the face touches. Beyond (the empty inside of a chart
            // whose coplanar faces lie far apart) nothing reads, and filling it ring by ring was
            // most of the bake of a mesh with many charts.
            bool changed = true;
            for (int pass = 0; changed && pass < g; ++pass) {
                changed = false;
                next.clear();
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x) {
                        const std::size_t at = map.index(x, y);
                        if (set[at]) continue;
                        for (const bool diagonal : {false, true}) {
                            int n = 0;
                            for (int dy = -1; dy <= 1; ++dy)
                                for (int dx = -1; dx <= 1; ++dx) {
                                    if ((dx == 0 && dy == 0) || ((dx != 0 && dy != 0) != diagonal)) continue;
                                    const int nx = x + dx, ny = y + dy;
                                    if (nx < x0 || ny < y0 || nx >= x1 || ny >= y1 || !set[map.index(nx, ny)]) continue;
                                    from[n++] = int(map.index(nx, ny));
                                }
                            if (n == 0) continue;
                            copy_mean(at, std::span<const int>(from, std::size_t(n)));
                            next.push_back(at);
                            changed = true;
                            break;
                        }
                    }
                for (const std::size_t at : next) set[at] = 1;
            }
        }
        in_chart = std::move(set);
    };
    const auto mean_of = [](auto& channel, std::size_t at, std::span<const int> from) {
        auto sum = channel[std::size_t(from[0])];
        for (std::size_t i = 1; i < from.size(); ++i) sum += channel[std::size_t(from[i])];
        channel[at] = sum * (1.0f / float(from.size()));
    };

    const auto start = std::chrono::steady_clock::now();
    run_pass(0, direct_texel);
    dilate([&](std::size_t at, std::span<const int> from) {
        mean_of(map.direct, at, from);
        mean_of(map.ao, at, from);
        mean_of(map.sun_visibility, at, from);
    });
    map.indirect.assign(texels, glm::vec3(0.0f));
    if (bounce_strata > 0) {
        run_pass(1, bounce_texel);
        dilate([&](std::size_t at, std::span<const int> from) { mean_of(map.indirect, at, from); });
    }
    map.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (settings.progress) settings.progress(1.0f);
    for (std::size_t i = 0; i < texels; ++i)
        if (in_chart[i]) {
            map.light[i] = map.direct[i] + settings.ambient * map.ao[i] + map.indirect[i];
            if (!std::isfinite(map.light[i].x + map.light[i].y + map.light[i].z))
                throw Error("lightmap: the baked light overflows floats (a light too bright for the scene's scale?)");
        }
    map.stats.threads = threads;
    for (int i = 0; i < threads; ++i) {
        map.stats.shadow_rays += shadow_rays[std::size_t(i)];
        map.stats.ao_rays += ao_rays[std::size_t(i)];
        map.stats.bounce_rays += bounce_rays[std::size_t(i)];
        map.stats.texels += baked[std::size_t(i)];
    }
    return map;
}

}  // namespace sinew::lightmap
