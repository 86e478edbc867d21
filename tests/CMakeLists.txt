find_package(GTest REQUIRED)
include(GoogleTest)

set(SINEW_ASSIMP_MODELS /usr/share/assimp/models CACHE PATH "assimp-testmodels folder")

# The modules whose tests make no GL context: under the sanitizers they run with LeakSanitizer
# (scripts/test turns it off for the rest: every process that loads Mesa's llvmpipe through glvnd
# ends with 112 bytes it cannot name, the driver being unloaded first).
set(sinew_leak_checked animation import raster engine cli)

# Where tests write what a person can look at. Made here, so that no test depends on another
# having made it first (a filtered run, ctest -R engine, on a fresh build folder).
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-out)

# One GoogleTest binary per module, from the files named <module>_*.cpp in tests/unit/. The
# renderer module holds the tests that need a GL context of the engine, the renderer and adoption.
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
  set(properties LABELS unit)
  if(SINEW_SANITIZE AND module IN_LIST sinew_leak_checked)
    # Appended to the ASAN_OPTIONS the run sets; the last setting of an option wins.
    list(APPEND properties ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=1")
  endif()
  gtest_discover_tests(${module}_tests TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

sinew_unit_test(animation sinew::animation sinew::demo)
sinew_unit_test(import sinew::import)
sinew_unit_test(raster sinew::raster sinew_tooling)
sinew_unit_test(cascades sinew::shadows sinew::platform PkgConfig::epoxy)
sinew_unit_test(lightmap sinew::lightmap_files)
sinew_unit_test(engine sinew::engine sinew_tooling)
sinew_unit_test(renderer sinew::renderer sinew::platform sinew::demo PkgConfig::epoxy)
sinew_unit_test(cli sinew_cli)
# The commands' output (tests/unit/commands_*.cpp) and the cascades command tests run the sinew
# binary; it is part of this build whenever samples are, so a missing one fails them.
if(TARGET sinew)
  sinew_unit_test(commands sinew::import sinew::engine)
  foreach(t cascades_tests commands_tests)
    target_compile_definitions(${t} PRIVATE SINEW_COMMAND="$<TARGET_FILE:sinew>")
    add_dependencies(${t} sinew)
  endforeach()
endif()

if(SINEW_SAMPLES)
  add_subdirectory(render)
endif()
if(SINEW_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---- Animation import (issue 3): the reference evaluator in import_tests reads Assimp's scene
# graph itself; walk_models loads every file of assimp-testmodels in a child process with a time
# limit each and compares each outcome (load, refused, crash, hang) with unit/walk_models.manifest,
# so a crash, a hang, or a file that stops (or starts) loading fails the test.
if(TARGET import_tests)
  find_package(assimp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(import_tests PRIVATE assimp::assimp nlohmann_json::nlohmann_json)
endif()
add_executable(walk_models unit/walk_models.cpp)
target_link_libraries(walk_models PRIVATE sinew::import)
add_test(NAME import_walk_models COMMAND walk_models ${SINEW_ASSIMP_MODELS}
  --manifest ${CMAKE_CURRENT_SOURCE_DIR}/unit/walk_models.manifest --seconds 60 --jobs 2)
# Mutation fuzzing through import::load_isolated, bounded by inputs and time: Assimp's crashes
# and hangs must come back as one error line, and the parent must never fail.
add_executable(fuzz_isolated fuzz/fuzz_isolated.cpp)
target_link_libraries(fuzz_isolated PRIVATE sinew::import)
add_test(NAME import_fuzz_isolated COMMAND fuzz_isolated ${SINEW_ASSIMP_MODELS} --runs 1500 --max-seconds 240
  --file-seconds 5 --seed 1 --keep ${CMAKE_BINARY_DIR}/test-out/fuzz_isolated)
# COST: CTest starts the longest tests first (a fresh clone has no timings of its own yet), so
# they run beside the short ones instead of after them.
set_tests_properties(import_fuzz_isolated PROPERTIES LABELS "import;slow;fuzz" TIMEOUT 600 COST 100)
set_tests_properties(import_walk_models PROPERTIES LABELS "import;slow" TIMEOUT 3000 COST 40)
# The `sinew info` and `sinew pose` commands on a real file and on bad input: the exit status
# (0, or 2 with one line naming the problem) and the text, through run_and_check.cmake.
function(sinew_command_test name code match)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -D CODE=${code} "-DMATCH=${match}" ${SINEW_CHECK_EXTRA}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake -- ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS import)
endfunction()
if(TARGET sinew)
  set(out ${CMAKE_BINARY_DIR}/test-out)
  sinew_command_test(import_info_anim_test 0
    "bone 'joint3' has no node in the hierarchy. its vertices keep their bind pose"
    $<TARGET_FILE:sinew> info ${SINEW_ASSIMP_MODELS}/X/anim_test.x)
  sinew_command_test(import_pose_simple_skin 0 "wrote .*: 1 meshes, 10 vertices"
    $<TARGET_FILE:sinew> pose ${SINEW_ASSIMP_MODELS}/glTF2/simple_skin/simple_skin.gltf --clip 0 --time 1.0
    --obj ${out}/simple_skin_1s.obj)
  set(SINEW_CHECK_EXTRA -DABSENT=${out}/never.obj)
  sinew_command_test(import_pose_missing_file 2 "^sinew pose: import: .*no_such_file.fbx: Unable to open file"
    $<TARGET_FILE:sinew> pose ${out}/no_such_file.fbx --obj ${out}/never.obj)
  sinew_command_test(import_pose_bad_clip 2 "^sinew pose: --clip: no clip named 'walk'"
    $<TARGET_FILE:sinew> pose ${SINEW_ASSIMP_MODELS}/X/anim_test.x --clip walk --obj ${out}/never.obj)
  set(SINEW_CHECK_EXTRA "")
  sinew_command_test(import_info_invalid_off 2 "^sinew info: import: .*OutOfMemory.off: the OFF header promises"
    $<TARGET_FILE:sinew> info ${SINEW_ASSIMP_MODELS}/invalid/OutOfMemory.off)
  # A file that crashes Assimp 5.2.5 in-process (a Half-Life model cut short) is one error line.
  add_test(NAME import_info_importer_crash COMMAND sh -c
    "head -c 2000 '${SINEW_ASSIMP_MODELS}/MDL/MDL (HL1)/unnamed_bones.mdl' > '${out}/cut_short.mdl' && exec \"$0\" \"$@\""
    # Plain, Assimp's SEGV kills the child; under AddressSanitizer its report exits 1 first, and
    # that report comes before the line (hence no ^ here).
    ${CMAKE_COMMAND} -D CODE=2 "-DMATCH=sinew info: import: [^\n]*cut_short.mdl: the importer crashed [(](signal 11|exit status 1 without a reply)[)]"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake -- $<TARGET_FILE:sinew> info ${out}/cut_short.mdl)
  set_tests_properties(import_info_importer_crash PROPERTIES LABELS import)

  # A refused render creates no output folder.
  set(SINEW_CHECK_EXTRA -DABSENT=${out}/render_refused)
  sinew_command_test(render_refused_leaves_no_folder 2 "^sinew render: import: .*no_such_file.fbx: "
    $<TARGET_FILE:sinew> render ${out}/no_such_file.fbx --out ${out}/render_refused)
  sinew_command_test(render_bad_skinning 2 "^sinew render: --skinning: 'quat' is not linear or dq"
    $<TARGET_FILE:sinew> render --demo --skinning quat --out ${out}/render_refused)
  set(SINEW_CHECK_EXTRA -DABSENT=${out}/never.obj)
  sinew_command_test(import_pose_bad_influences 2 "^sinew pose: --influences: '9' is outside 1..8"
    $<TARGET_FILE:sinew> pose ${SINEW_ASSIMP_MODELS}/FBX/huesitos.fbx --influences 9 --obj ${out}/never.obj)
  set(SINEW_CHECK_EXTRA "")

  # --help on every program and subcommand: usage on stdout, exit 0, no window (no display).
  foreach(command cascades compare contact-sheet info render view validate pose)
    add_test(NAME help_sinew_${command} COMMAND ${CMAKE_COMMAND} -D CODE=0 "-DMATCH=^usage: sinew ${command} "
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake -- $<TARGET_FILE:sinew> ${command} --help)
    set_tests_properties(help_sinew_${command} PROPERTIES LABELS cli ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:")
  endforeach()
  foreach(sample ${SINEW_SAMPLE_NAMES})
    add_test(NAME help_${sample} COMMAND ${CMAKE_COMMAND} -D CODE=0 "-DMATCH=^usage: ${sample} \\[--"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake -- $<TARGET_FILE:${sample}> --help)
    set_tests_properties(help_${sample} PROPERTIES LABELS cli ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:")
  endforeach()
  # A sample with flags of its own names them too.
  add_test(NAME help_09_lightmaps_own_flags COMMAND ${CMAKE_COMMAND} -D CODE=0
    "-DMATCH=\\[--method one-pass[|]two-pass[|]alternate\\] \\[--bake\\] \\[--no-character\\] \\[--cascades M\\]"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake -- $<TARGET_FILE:09_lightmaps> --help)
  set_tests_properties(help_09_lightmaps_own_flags PROPERTIES LABELS cli ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:")
endif()
# ---- end of animation import block

# ---- Targets along the arrows: the GL engine makes no window or context, the GL-free parts
# link without GL, and the public headers sit beside a game's own GL loader.
foreach(part animation cascades raster lightmap)
  add_executable(link_only_${part} link/only_${part}.cpp)
  target_link_libraries(link_only_${part} PRIVATE sinew::${part})
endforeach()
add_test(NAME link_targets_along_the_arrows
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link/check_links.sh $<TARGET_FILE:sinew_engine>
          $<TARGET_FILE:link_only_animation> $<TARGET_FILE:link_only_cascades> $<TARGET_FILE:link_only_raster>
          $<TARGET_FILE:link_only_lightmap>)
set_tests_properties(link_targets_along_the_arrows PROPERTIES LABELS unit)
add_executable(link_own_loader_headers link/own_loader_headers.cpp)
target_link_libraries(link_own_loader_headers PRIVATE sinew::renderer sinew::platform)
add_test(NAME link_own_loader_headers COMMAND link_own_loader_headers)
set_tests_properties(link_own_loader_headers PROPERTIES LABELS unit)
