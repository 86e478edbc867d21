# sinew::lightmap: the handbook's baked lighting, GL-free and file-free: chart atlas, BVH shadow
# rays, Lambert with inverse-square falloff, ambient occlusion, one bounce, dilation. GLM and
# threads only (tests/link/only_lightmap.cpp checks its ldd).
find_package(Threads REQUIRED)
sinew_library(lightmap)
target_link_libraries(sinew_lightmap PUBLIC sinew::animation PRIVATE Threads::Threads)

# sinew::lightmap_files: the baked map as files, EXR and PNG through OpenImageIO (which on
# Debian brings libGLX along, so it stays out of the baker).
add_subdirectory(files)
