# libFuzzer targets, built with clang (-DSINEW_FUZZ=ON, CXX=clang++): alone in a tree of their own
# (scripts/fuzz by hand) or beside the tests in the sanitizer tree (scripts/test), so CI compiles
# the code they drive once. scripts/fuzz runs each for a bounded number of inputs.
add_executable(fuzz_import fuzz_import.cpp)
target_link_libraries(fuzz_import PRIVATE sinew::import)
add_executable(fuzz_arguments fuzz_arguments.cpp)
target_link_libraries(fuzz_arguments PRIVATE sinew_cli)
foreach(target fuzz_import fuzz_arguments)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# Coverage for the mutator in the code it drives: the argument parser and sinew's side of the
# import (Assimp is Debian's build, without it). Only there, so the rest of a sanitizer tree's
# tests run without the instrumentation's cost.
target_compile_options(sinew_cli PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(sinew_import PRIVATE -fsanitize=fuzzer-no-link)
