# sinew::shadows: cascade math (pure, testable), GL shadow maps and their visualization.
sinew_library(shadows)
target_link_libraries(sinew_shadows PUBLIC sinew::engine)
