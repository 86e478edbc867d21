# sinew::renderer: the frame (per-cascade culling, depth passes, lit pass, views) for skinned
# characters and static meshes.
sinew_library(renderer)
target_link_libraries(sinew_renderer PUBLIC sinew::shadows PRIVATE PkgConfig::epoxy)
