add_library(sinew_cli STATIC common/cli.cpp)
target_include_directories(sinew_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(sinew_cli PUBLIC sinew::animation)

add_library(sinew_sample_support STATIC common/sample.cpp)
target_link_libraries(sinew_sample_support PUBLIC sinew_cli sinew::engine)
target_compile_definitions(sinew_sample_support PRIVATE SINEW_SAMPLE_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/assets")

# The course samples, one program each: samples/NN_name/main.cpp.
set(SINEW_SAMPLE_NAMES "" CACHE INTERNAL "")
file(GLOB sample_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*)
foreach(dir ${sample_dirs})
  get_filename_component(name ${dir} NAME)
  if(EXISTS ${dir}/main.cpp)
    add_executable(${name} ${dir}/main.cpp)
    target_link_libraries(${name} PRIVATE sinew_sample_support)
    set(SINEW_SAMPLE_NAMES ${SINEW_SAMPLE_NAMES} ${name} CACHE INTERNAL "")
  endif()
endforeach()

file(GLOB sinew_command_sources CONFIGURE_DEPENDS viewer/*.cpp)
add_executable(sinew ${sinew_command_sources})
target_link_libraries(sinew PRIVATE sinew_sample_support sinew::import)
