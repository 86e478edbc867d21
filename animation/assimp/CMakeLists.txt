# sinew::import: Assimp -> sinew::animation::Model. glTF animation samplers are read from the
# file's JSON (nlohmann-json, header-only, so nothing of it reaches an installed consumer).
sinew_library(import)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(sinew_import PUBLIC sinew::animation PRIVATE assimp::assimp
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
