# libFuzzer targets, built with clang (-DSINEW_FUZZ=ON, CXX=clang++). scripts/test runs each
# for a bounded time on the files of assimp-testmodels as the corpus.
add_executable(fuzz_import fuzz_import.cpp)
target_link_libraries(fuzz_import PRIVATE sinew::import)
add_executable(fuzz_arguments fuzz_arguments.cpp)
target_link_libraries(fuzz_arguments PRIVATE sinew_cli)
foreach(target fuzz_import fuzz_arguments)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
