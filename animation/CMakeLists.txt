# sinew::animation: GL-free, GLM only.
sinew_library(animation)
target_link_libraries(sinew_animation PUBLIC glm::glm)

add_subdirectory(assimp)
