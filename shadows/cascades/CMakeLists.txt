# sinew::cascades: the cascade math (splits, fitting, snapping, culling, report data and the
# diagram), GL-free: a game on Vulkan or Direct3D links this alone.
sinew_library(cascades)
target_link_libraries(sinew_cascades PUBLIC sinew::animation sinew::raster)
