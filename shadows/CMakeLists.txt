add_subdirectory(cascades)

# sinew::shadows: GL shadow maps (cascade arrays and single maps), their uniforms and views.
sinew_library(shadows)
target_link_libraries(sinew_shadows PUBLIC sinew::engine sinew::cascades PRIVATE PkgConfig::epoxy)
add_subdirectory(lightmap)
