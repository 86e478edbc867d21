# sinew::demo: the procedural demo character, sample content shared by the samples, the tests,
# the benchmarks and the consumer game. GL-free; not part of the runtime.
sinew_library(demo)
target_link_libraries(sinew_demo PUBLIC sinew::animation)
