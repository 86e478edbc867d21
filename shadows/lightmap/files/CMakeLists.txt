sinew_library(lightmap_files)
target_link_libraries(sinew_lightmap_files PUBLIC sinew::lightmap PRIVATE OpenImageIO::OpenImageIO)
