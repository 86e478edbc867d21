cmake_minimum_required(VERSION 3.25)
project(sinew VERSION 0.1.0 DESCRIPTION "Skeletal animation and shadows on GL 3.3 / GLES 3.0" LANGUAGES CXX)

option(SINEW_SAMPLES "Build the course samples and the sinew command" ${PROJECT_IS_TOP_LEVEL})
option(SINEW_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(SINEW_BENCHMARKS "Build the Google Benchmark binaries" ${PROJECT_IS_TOP_LEVEL})
option(SINEW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SINEW_FUZZ "Build the libFuzzer targets only (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
endif()

# Directory-scoped, so a game that add_subdirectory()s sinew keeps its own flags.
add_compile_options(-Wall -Wextra)
if(SINEW_SANITIZE OR SINEW_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SINEW_FUZZ)
  # Coverage for the fuzzer in every library it drives; the targets add the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(SINEW_SAMPLES OFF)
  set(SINEW_TESTS OFF)
  set(SINEW_BENCHMARKS OFF)
endif()

include(GNUInstallDirs)
include(cmake/sinew_shaders.cmake)
include(cmake/sinew_library.cmake)

include(cmake/sinew_dependencies.cmake)

# Arrows point one way: animation <- raster <- cascades; animation, raster <- engine <- shadows
# (with cascades) <- renderer; engine <- platform; animation <- demo. See docs/DESIGN.md.
add_subdirectory(animation)
add_subdirectory(raster)
add_subdirectory(engine)
add_subdirectory(platform)
add_subdirectory(shadows)
add_subdirectory(renderer)
add_subdirectory(demo)
if(SINEW_SAMPLES OR SINEW_TESTS OR SINEW_BENCHMARKS)
  add_subdirectory(tooling)
endif()

# The command-line parser of the samples and the sinew command (fuzzed on its own).
if(SINEW_SAMPLES OR SINEW_FUZZ)
  add_library(sinew_cli STATIC samples/common/cli.cpp)
  target_include_directories(sinew_cli PUBLIC ${PROJECT_SOURCE_DIR}/samples/common)
  target_link_libraries(sinew_cli PUBLIC sinew::animation)
endif()
if(SINEW_SAMPLES)
  add_subdirectory(samples)
endif()
if(SINEW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SINEW_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/sinew_install.cmake)
