// Links sinew::raster alone (the software rasterizer a tool would use). Its ldd must name no
// GL, EGL, GLFW, libepoxy or OpenImageIO (tests/link/check_links.sh).
#include <sinew/raster/raster.hpp>

#include <cstdio>

int main() {
    using namespace sinew::raster;
    Image image(32, 32);
    fill_triangle_sweep(image, {2, 2}, {30, 4}, {10, 28}, {255, 0, 0, 255});
    int painted = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) painted += get_pixel(image, x, y).r == 255;
    std::printf("%d pixels painted\n", painted);
    return painted > 100 ? 0 : 1;
}
