find_package(benchmark REQUIRED)

# One Google Benchmark binary per bench_*.cpp. CTest runs each once, briefly, so a broken
# benchmark fails CI (bench_main.hpp: SkipWithError exits 1); the figures in the notes come from
# full runs by hand.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sinew::import sinew::renderer sinew::platform sinew::demo sinew::raster sinew::lightmap PkgConfig::epoxy
    $<TARGET_NAME_IF_EXISTS:sinew_scene> $<TARGET_NAME_IF_EXISTS:sinew_lightmap_scene> benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE SINEW_ASSIMP_MODELS="${SINEW_ASSIMP_MODELS}")
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001)
  set_tests_properties(${name}_smoke PROPERTIES LABELS bench TIMEOUT 300)
endforeach()
