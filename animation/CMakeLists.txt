# sinew::animation: GL-free, GLM only.
file(GLOB animation_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(sinew_animation ${animation_sources})
add_library(sinew::animation ALIAS sinew_animation)
set_target_properties(sinew_animation PROPERTIES EXPORT_NAME animation OUTPUT_NAME sinew_animation)
target_include_directories(sinew_animation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sinew_animation PUBLIC glm::glm)

add_subdirectory(assimp)
