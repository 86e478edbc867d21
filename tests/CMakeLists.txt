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
  gtest_discover_tests(${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;${module}")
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
