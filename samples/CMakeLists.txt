
add_library(sinew_sample_support STATIC common/sample.cpp common/framing.cpp common/output_folder.cpp)
target_link_libraries(sinew_sample_support PUBLIC sinew_cli sinew::engine sinew::platform PkgConfig::epoxy)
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

# The software rasterizer's sample reads model files too.
target_link_libraries(08_software_raster PRIVATE sinew::import sinew::raster sinew::demo)

# The sample content the sinew command draws through the frame renderer (demo or file, ground,
# boxes, camera framing), also used by the benchmarks.
add_library(sinew_scene STATIC viewer/scene.cpp viewer/model_file.cpp viewer/retarget_file.cpp
  viewer/follow_camera.cpp)
target_link_libraries(sinew_scene PUBLIC sinew_sample_support sinew::import sinew::renderer sinew::demo)
target_include_directories(sinew_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/viewer)

file(GLOB sinew_command_sources CONFIGURE_DEPENDS viewer/cmd_*.cpp viewer/main.cpp)
add_executable(sinew ${sinew_command_sources})
find_package(PkgConfig REQUIRED)
pkg_check_modules(imgui REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 REQUIRED)
find_package(nlohmann_json REQUIRED)
# Dear ImGui's GLFW and OpenGL 3 backends are inside Debian's libimgui.a; their headers are here.
target_include_directories(sinew PRIVATE /usr/include/imgui/backends)
target_link_libraries(sinew PRIVATE sinew_scene sinew_tooling sinew::lightmap_files
  PkgConfig::imgui glfw nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

# 09_lightmaps' scene (the baked static scene, the walking character, real-time cascades), also
# drawn by the benchmarks.
add_library(sinew_lightmap_scene STATIC 09_lightmaps/lightmapped_scene.cpp)
target_link_libraries(sinew_lightmap_scene PUBLIC sinew_sample_support sinew::lightmap_files sinew::renderer sinew::demo PRIVATE PkgConfig::epoxy)
target_include_directories(sinew_lightmap_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/09_lightmaps)
target_link_libraries(09_lightmaps PRIVATE sinew_lightmap_scene)
