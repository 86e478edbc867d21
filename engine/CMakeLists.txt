# sinew::engine: GL through libepoxy, EGL/GLFW contexts, programs, meshes, textures and images
# (OpenImageIO), framebuffers, cameras, the transform hierarchy and the software rasterizer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET epoxy)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config names /usr/include/opencv4 although sinew needs no OpenCV;
# drop that path so the package works without libopencv-dev installed.
foreach(property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${property})
  if(dirs)
    list(FILTER dirs EXCLUDE REGEX "opencv")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${property} "${dirs}")
  endif()
endforeach()
find_package(glfw3 REQUIRED)

file(GLOB engine_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(sinew_engine ${engine_sources})
add_library(sinew::engine ALIAS sinew_engine)
set_target_properties(sinew_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME sinew_engine)
target_include_directories(sinew_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sinew_engine
  PUBLIC sinew::animation PkgConfig::epoxy
  PRIVATE OpenImageIO::OpenImageIO glfw)
sinew_embed_shaders(sinew_engine ${PROJECT_SOURCE_DIR}/shaders)
