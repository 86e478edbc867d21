// Links sinew::cascades alone (the cascade math a Vulkan or Direct3D game would use). Its ldd
// must name no GL, EGL, GLFW, libepoxy or OpenImageIO (tests/link/check_links.sh).
#include <sinew/shadows/cascade_report.hpp>
#include <sinew/shadows/cascades.hpp>

#include <cstdio>

int main() {
    using namespace sinew::shadows;
    CascadeSettings settings;
    CascadeCamera camera;
    const CascadeSet set = compute_cascades(settings, camera, {-0.3f, -1.0f, -0.2f});
    const auto diagram = cascade_diagram(set, camera, 64, 64);
    std::printf("%d cascades, first split at %g, diagram %dx%d\n", set.count, set.splits[1], diagram.width, diagram.height);
    return set.count == settings.count && !diagram.empty() ? 0 : 1;
}
