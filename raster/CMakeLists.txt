# sinew::raster: GL-free and file-free: the RGBA8 Image and the software rasterizer (Bresenham,
# line sweep and edge-function triangles, depth buffer, flat / Gouraud / wireframe / mask).
sinew_library(raster)
target_link_libraries(sinew_raster PUBLIC sinew::animation)
