# sinew_tooling: test and tool code (image comparison, contact sheets, silhouettes, the
# transform-feedback capture of skinned positions). Only the sinew command and the tests link
# it; it is not installed.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sinew_tooling STATIC ${sources})
target_include_directories(sinew_tooling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sinew_tooling PUBLIC sinew::engine sinew::raster PRIVATE OpenImageIO::OpenImageIO PkgConfig::epoxy)
