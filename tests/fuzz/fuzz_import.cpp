// libFuzzer target for the importer: an input is "EXT\n" and then a model file's bytes, written
// to a file with that extension so Assimp picks its reader by name, as it does for users. The
// corpus is every file of assimp-testmodels prefixed so (scripts/fuzz makes it). Every input
// must end in a Model or a sinew::Error: no crash, no hang, no sanitizer report.
#include <sinew/animation/error.hpp>
#include <sinew/import/load.hpp>

#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::size_t newline = 0;
    while (newline < size && newline < 8 && data[newline] != '\n') ++newline;
    if (newline == size || data[newline] != '\n') return 0;
    std::string extension(reinterpret_cast<const char*>(data), newline);
    for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
    // The skeletal formats sinew names; mutations that change the name stay among them.
    if (extension != "gltf" && extension != "glb" && extension != "fbx" && extension != "dae" && extension != "x" &&
        extension != "bvh")
        return 0;
    const std::string path = "/tmp/sinew-fuzz-import-" + std::to_string(getpid()) + "." + extension;
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data + newline + 1, 1, size - newline - 1, f);
        std::fclose(f);
    } else {
        return 0;
    }
    try {
        sinew::import::Options options;
        options.max_palette_joints = 32;
        (void)sinew::import::load(path, options);
    } catch (const sinew::Error&) {
    }
    std::remove(path.c_str());
    return 0;
}
