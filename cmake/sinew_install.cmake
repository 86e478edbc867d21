# cmake --install puts the libraries, their headers, the shaders and a relocatable package
# config under the prefix; find_package(sinew 0.1 COMPONENTS ...) then gives sinew::animation,
# sinew::import, sinew::engine, sinew::shadows, sinew::lightmap and sinew::lightmap_files.
include(CMakePackageConfigHelpers)

set(SINEW_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/sinew)
set(SINEW_INSTALL_SHADERDIR ${CMAKE_INSTALL_DATADIR}/sinew/shaders)

install(TARGETS sinew_animation sinew_import sinew_raster sinew_cascades sinew_demo sinew_engine sinew_platform
  sinew_shadows sinew_renderer sinew_lightmap sinew_lightmap_files EXPORT sinewTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(dir animation/include animation/assimp/include raster/include shadows/cascades/include demo/include
    engine/include platform/include shadows/include renderer/include shadows/lightmap/include shadows/lightmap/files/include)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/ DESTINATION ${SINEW_INSTALL_SHADERDIR})
install(EXPORT sinewTargets NAMESPACE sinew:: DESTINATION ${SINEW_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sinewConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sinewConfig.cmake
  INSTALL_DESTINATION ${SINEW_INSTALL_CMAKEDIR}
  PATH_VARS SINEW_INSTALL_SHADERDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sinewConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sinewConfig.cmake ${PROJECT_BINARY_DIR}/sinewConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/sinew_dependencies.cmake
  DESTINATION ${SINEW_INSTALL_CMAKEDIR})
