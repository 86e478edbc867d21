# sinew::engine: GL through libepoxy, EGL/GLFW contexts, programs, meshes, textures and images
# (OpenImageIO), framebuffers, cameras, the transform hierarchy and the software rasterizer.
file(GLOB engine_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(sinew_engine ${engine_sources})
add_library(sinew::engine ALIAS sinew_engine)
set_target_properties(sinew_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME sinew_engine)
target_include_directories(sinew_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sinew_engine
  PUBLIC sinew::animation PkgConfig::epoxy
  PRIVATE OpenImageIO::OpenImageIO glfw ${CMAKE_DL_LIBS})
sinew_embed_shaders(sinew_engine ${PROJECT_SOURCE_DIR}/shaders)
