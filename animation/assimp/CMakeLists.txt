# sinew::import: Assimp -> sinew::animation::Model.
sinew_library(import)
target_link_libraries(sinew_import PUBLIC sinew::animation PRIVATE assimp::assimp)
