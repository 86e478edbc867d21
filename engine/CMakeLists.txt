# sinew::engine: GL through libepoxy (inside its sources only), the adopted context, programs,
# meshes, textures and image files (OpenImageIO), render targets, cameras, the transform
# hierarchy and skinned models on the GPU. It makes no context and no window.
sinew_library(engine)
target_link_libraries(sinew_engine
  PUBLIC sinew::animation sinew::raster
  PRIVATE PkgConfig::epoxy OpenImageIO::OpenImageIO ${CMAKE_DL_LIBS})
sinew_embed_shaders(sinew_engine ${PROJECT_SOURCE_DIR}/shaders)
