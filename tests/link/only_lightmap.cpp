// Links sinew::lightmap alone (a bake in a tool or a game without GL). Its ldd must name no GL,
// EGL, GLFW, libepoxy or OpenImageIO (tests/link/check_links.sh).
#include <sinew/lightmap/bake.hpp>

#include <cstdio>

int main() {
    auto settings = sinew::lightmap::demo_bake_settings();
    settings.atlas.texels_per_unit = 2.0f;
    settings.ao_samples = 4;
    settings.bounce_samples = 0;
    const auto map = sinew::lightmap::bake(sinew::lightmap::demo_scene(), settings);
    std::printf("%dx%d lightmap, %llu texels\n", map.width(), map.height(), static_cast<unsigned long long>(map.stats.texels));
    return map.stats.texels > 0 ? 0 : 1;
}
