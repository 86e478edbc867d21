# sinew::lightmap: the handbook's baked lighting, GL-free: chart atlas, BVH shadow rays, Lambert
# with inverse-square falloff, ambient occlusion, dilation. OpenImageIO is private and used only
# by output.cpp (EXR/PNG files); the bake itself needs GLM alone.
find_package(Threads REQUIRED)
sinew_library(lightmap)
target_link_libraries(sinew_lightmap PUBLIC sinew::animation PRIVATE OpenImageIO::OpenImageIO Threads::Threads)
