# sinew::engine: GL through libepoxy, EGL/GLFW contexts, programs, meshes, textures and images
# (OpenImageIO), framebuffers, cameras, the transform hierarchy and the software rasterizer.
sinew_library(engine)
target_link_libraries(sinew_engine
  PUBLIC sinew::animation PkgConfig::epoxy
  PRIVATE OpenImageIO::OpenImageIO glfw ${CMAKE_DL_LIBS})
sinew_embed_shaders(sinew_engine ${PROJECT_SOURCE_DIR}/shaders)
