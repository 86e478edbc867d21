# sinew::shadows: cascade math (pure, testable), GL shadow maps and their visualization.
file(GLOB shadows_sources CONFIGURE_DEPENDS src/*.cpp)
if(NOT shadows_sources)
  return()
endif()
add_library(sinew_shadows ${shadows_sources})
add_library(sinew::shadows ALIAS sinew_shadows)
set_target_properties(sinew_shadows PROPERTIES EXPORT_NAME shadows OUTPUT_NAME sinew_shadows)
target_include_directories(sinew_shadows PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sinew_shadows PUBLIC sinew::engine)
