# sinew::import: Assimp -> sinew::animation::Model.
file(GLOB import_sources CONFIGURE_DEPENDS src/*.cpp)
add_library(sinew_import ${import_sources})
add_library(sinew::import ALIAS sinew_import)
set_target_properties(sinew_import PROPERTIES EXPORT_NAME import OUTPUT_NAME sinew_import)
target_include_directories(sinew_import PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sinew_import PUBLIC sinew::animation PRIVATE assimp::assimp)
