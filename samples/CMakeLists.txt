add_library(sinew_cli STATIC common/cli.cpp)
target_include_directories(sinew_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(sinew_cli PUBLIC sinew::animation)

file(GLOB sinew_command_sources CONFIGURE_DEPENDS viewer/*.cpp)
add_executable(sinew ${sinew_command_sources})
target_link_libraries(sinew PRIVATE sinew_cli sinew::engine sinew::import)
