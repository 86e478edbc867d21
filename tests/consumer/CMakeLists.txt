# A tiny game that embeds sinew: built against an installed sinew (find_package) or, with
# -DSINEW_SOURCE_DIR=..., through add_subdirectory. scripts/test builds and runs it both ways.
# It brings its own EGL context and its own GL declarations (Khronos' glcorearb.h, loaded
# through eglGetProcAddress): sinew's public headers include no GL loader.
cmake_minimum_required(VERSION 3.25)
project(sinew_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)

set(SINEW_SOURCE_DIR "" CACHE PATH "sinew's source folder, to embed it with add_subdirectory")
if(SINEW_SOURCE_DIR)
  set(SINEW_SAMPLES OFF CACHE BOOL "" FORCE)
  set(SINEW_TESTS OFF CACHE BOOL "" FORCE)
  set(SINEW_BENCHMARKS OFF CACHE BOOL "" FORCE)
  add_subdirectory(${SINEW_SOURCE_DIR} sinew)
else()
  find_package(sinew 0.1 REQUIRED COMPONENTS animation import demo engine renderer)
endif()
find_package(OpenGL REQUIRED COMPONENTS EGL)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sinew::renderer sinew::import sinew::demo OpenGL::EGL)
