# sinew::platform: contexts sinew makes itself (headless EGL, a GLFW window) for the samples,
# the sinew command, the tests and games that want them. The engine makes none.
sinew_library(platform)
target_link_libraries(sinew_platform PUBLIC sinew::engine PRIVATE PkgConfig::epoxy glfw)
