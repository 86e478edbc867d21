# The system packages sinew's libraries link, found the same way in the build and in an
# installed sinewConfig.cmake (the static libraries carry these in their link interface).
# SINEW_NEEDS lists the components to find packages for (all when unset): a game that asks
# only for sinew::animation needs only GLM.
include(CMakeFindDependencyMacro)
if(NOT DEFINED SINEW_NEEDS)
  set(SINEW_NEEDS animation import raster cascades demo engine platform shadows renderer lightmap lightmap_files)
endif()
find_dependency(glm)
if(import IN_LIST SINEW_NEEDS)
  find_dependency(assimp)
endif()
# sinew::lightmap (GL-free) links threads; sinew::lightmap_files, OpenImageIO.
if(lightmap IN_LIST SINEW_NEEDS OR lightmap_files IN_LIST SINEW_NEEDS)
  find_dependency(Threads)
endif()
# The GL components need libepoxy and OpenImageIO (the engine's image files); only the platform
# (sinew's own EGL and GLFW contexts) needs GLFW. The GL-free ones need GLM alone.
set(sinew_gl_components engine platform shadows renderer)
set(sinew_needs_gl FALSE)
foreach(component ${sinew_gl_components})
  if(component IN_LIST SINEW_NEEDS)
    set(sinew_needs_gl TRUE)
  endif()
endforeach()
if(NOT sinew_needs_gl AND NOT lightmap_files IN_LIST SINEW_NEEDS)
  return()
endif()
if(sinew_needs_gl)
  find_dependency(PkgConfig)
  if(NOT TARGET PkgConfig::epoxy)
    pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET epoxy)
  endif()
endif()
find_dependency(OpenImageIO)
if(platform IN_LIST SINEW_NEEDS)
  find_dependency(glfw3)
endif()

# Debian's OpenImageIO config names /usr/include/opencv4 although sinew needs no OpenCV;
# drop that path so the package works without libopencv-dev installed.
foreach(property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(sinew_oiio_dirs OpenImageIO::OpenImageIO ${property})
  if(sinew_oiio_dirs)
    list(FILTER sinew_oiio_dirs EXCLUDE REGEX "opencv")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${property} "${sinew_oiio_dirs}")
  endif()
endforeach()
