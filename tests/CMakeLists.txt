find_package(GTest REQUIRED)
include(GoogleTest)

set(SINEW_ASSIMP_MODELS /usr/share/assimp/models CACHE PATH "assimp-testmodels folder")

# One GoogleTest binary per module, from the files named <module>_*.cpp in tests/unit/.
function(sinew_unit_test module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}_*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${module}_tests ${sources})
  target_link_libraries(${module}_tests PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${module}_tests PRIVATE
    SINEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SINEW_ASSIMP_MODELS="${SINEW_ASSIMP_MODELS}"
    SINEW_TEST_OUT="${CMAKE_BINARY_DIR}/test-out")
  gtest_discover_tests(${module}_tests TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

sinew_unit_test(animation sinew::animation)
sinew_unit_test(import sinew::import)
sinew_unit_test(raster sinew::engine)
sinew_unit_test(cascades sinew::shadows)
sinew_unit_test(engine sinew::engine)
sinew_unit_test(cli sinew_cli)

if(SINEW_SAMPLES)
  add_subdirectory(render)
endif()
if(SINEW_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---- Animation import (issue 3): the reference evaluator in import_tests reads Assimp's scene
# graph itself; walk_models loads every file of assimp-testmodels in a child process with a time
# limit each, so a crash or hang in any of them fails the test.
if(TARGET import_tests)
  find_package(assimp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(import_tests PRIVATE assimp::assimp nlohmann_json::nlohmann_json)
endif()
add_executable(walk_models unit/walk_models.cpp)
target_link_libraries(walk_models PRIVATE sinew::import)
add_test(NAME import_walk_models COMMAND walk_models ${SINEW_ASSIMP_MODELS} --seconds 60 --jobs 2)
# Mutation fuzzing through import::load_isolated, bounded by inputs and time: Assimp's crashes
# and hangs must come back as one error line, and the parent must never fail.
add_executable(fuzz_isolated fuzz/fuzz_isolated.cpp)
target_link_libraries(fuzz_isolated PRIVATE sinew::import)
add_test(NAME import_fuzz_isolated COMMAND fuzz_isolated ${SINEW_ASSIMP_MODELS} --runs 1500 --max-seconds 240
  --file-seconds 5 --seed 1 --keep ${CMAKE_BINARY_DIR}/test-out/fuzz_isolated)
set_tests_properties(import_fuzz_isolated PROPERTIES LABELS "import;slow;fuzz" TIMEOUT 600)
set_tests_properties(import_walk_models PROPERTIES LABELS "import;slow" TIMEOUT 3000)
# The `sinew info` and `sinew pose` commands on a real file and on bad input (exit 2, one line).
if(TARGET sinew)
  set(out ${CMAKE_BINARY_DIR}/test-out)
  add_test(NAME import_info_anim_test COMMAND sinew info ${SINEW_ASSIMP_MODELS}/X/anim_test.x)
  set_tests_properties(import_info_anim_test PROPERTIES LABELS import
    PASS_REGULAR_EXPRESSION "bone 'joint3' has no node in the hierarchy; its vertices keep their bind pose")
  add_test(NAME import_pose_simple_skin COMMAND sinew pose ${SINEW_ASSIMP_MODELS}/glTF2/simple_skin/simple_skin.gltf
    --clip 0 --time 1.0 --obj ${out}/simple_skin_1s.obj)
  set_tests_properties(import_pose_simple_skin PROPERTIES LABELS import PASS_REGULAR_EXPRESSION "wrote .*: 1 meshes, 10 vertices")
  add_test(NAME import_pose_missing_file COMMAND sinew pose ${out}/no_such_file.fbx --obj ${out}/never.obj)
  set_tests_properties(import_pose_missing_file PROPERTIES LABELS import WILL_FAIL TRUE)
  add_test(NAME import_pose_bad_clip COMMAND sinew pose ${SINEW_ASSIMP_MODELS}/X/anim_test.x --clip walk --obj ${out}/never.obj)
  set_tests_properties(import_pose_bad_clip PROPERTIES LABELS import PASS_REGULAR_EXPRESSION "^sinew pose: --clip: no clip named 'walk'")
  add_test(NAME import_info_invalid_off COMMAND sinew info ${SINEW_ASSIMP_MODELS}/invalid/OutOfMemory.off)
  set_tests_properties(import_info_invalid_off PROPERTIES LABELS import PASS_REGULAR_EXPRESSION "^sinew info: import: .*OutOfMemory.off: the OFF header promises")
endif()
# ---- end of animation import block
