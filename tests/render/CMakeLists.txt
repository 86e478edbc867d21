# Samples as tests: each runs headless on both APIs, its frames are compared with the goldens
# in tests/golden/ and checked for something semantic. Regenerate goldens with
#   SINEW_UPDATE_GOLDEN=1 ctest --test-dir build -L render
# and open every changed PNG before committing it.
# Running a program of the build and checking a refused run's one line (process.hpp), compiled
# once for the three test programs that run others.
add_library(sinew_test_process STATIC process.cpp)
target_link_libraries(sinew_test_process PUBLIC GTest::gtest)
target_include_directories(sinew_test_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sinew_test_process PRIVATE SINEW_BIN_DIR="$<TARGET_FILE_DIR:sinew>")

add_executable(render_tests sample_tests.cpp bad_input_tests.cpp validate_report_tests.cpp skinning_tests.cpp silhouette_tests.cpp software_raster_sample_tests.cpp)
target_link_libraries(render_tests PRIVATE sinew_test_process sinew::renderer sinew::platform sinew::import sinew::demo sinew_tooling PkgConfig::epoxy GTest::gtest_main)
foreach(sample ${SINEW_SAMPLE_NAMES})
  add_dependencies(render_tests ${sample})
endforeach()
add_dependencies(render_tests sinew)
target_compile_definitions(render_tests PRIVATE
  SINEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SINEW_ASSIMP_MODELS="${SINEW_ASSIMP_MODELS}"
  SINEW_TEST_OUT="${CMAKE_BINARY_DIR}/test-out")
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render TIMEOUT 300)

# Opens and closes every windowed sample in a real window under Xvfb (08 has no window).
set(windowed_samples ${SINEW_SAMPLE_NAMES})
list(FILTER windowed_samples EXCLUDE REGEX "08_software_raster")
add_test(NAME windowed_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/windowed_smoke.sh $<TARGET_FILE_DIR:sinew> ${windowed_samples})
set_tests_properties(windowed_smoke PROPERTIES LABELS "render;window" TIMEOUT 300 COST 30)

# The project's own golden frames of skinned models go through `sinew validate`, the path
# users validate their scenes with: the demo character and real files, with semantic checks.
add_test(NAME validate_goldens
  COMMAND sinew validate ${PROJECT_SOURCE_DIR}/tests/golden/validate/spec.json
          --golden ${PROJECT_SOURCE_DIR}/tests/golden/validate --report ${CMAKE_BINARY_DIR}/test-out/validate)
set_tests_properties(validate_goldens PROPERTIES LABELS render TIMEOUT 300)

# `sinew pose --joints/--root-motion/--ik` and `sinew info`'s events (issue 14), against the
# runtime in-process; only needs the command, not the samples.
find_package(nlohmann_json REQUIRED)
add_executable(motion_command_tests motion_command_tests.cpp)
target_link_libraries(motion_command_tests PRIVATE sinew_test_process sinew::import sinew::demo nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(motion_command_tests sinew)
target_compile_definitions(motion_command_tests PRIVATE
  SINEW_ASSIMP_MODELS="${SINEW_ASSIMP_MODELS}"
  SINEW_TEST_OUT="${CMAKE_BINARY_DIR}/test-out")
gtest_discover_tests(motion_command_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "render;motion" TIMEOUT 300)

# The --motion demo scene itself (issue 14): the path, the turn, the feet on the step.
add_executable(motion_scene_tests motion_scene_tests.cpp)
target_link_libraries(motion_scene_tests PRIVATE sinew_scene sinew::platform GTest::gtest_main)
gtest_discover_tests(motion_scene_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "render;motion" TIMEOUT 300)

# 09_lightmaps and `sinew bake` (issue 16): frames, the baked/real-time agreement, the cache, bad input.
add_executable(lightmap_render_tests lightmap_sample_tests.cpp)
target_link_libraries(lightmap_render_tests PRIVATE sinew_test_process sinew::engine sinew_tooling GTest::gtest_main GTest::gmock)
add_dependencies(lightmap_render_tests 09_lightmaps sinew)
target_compile_definitions(lightmap_render_tests PRIVATE
  SINEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SINEW_ASSIMP_MODELS="${SINEW_ASSIMP_MODELS}"
  SINEW_TEST_OUT="${CMAKE_BINARY_DIR}/test-out")
gtest_discover_tests(lightmap_render_tests TEST_PREFIX "lightmap." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render TIMEOUT 300 COST 8)
