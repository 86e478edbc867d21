#pragma once
// Shader programs from the GLSL files in shaders/: no #version line in the sources, the right
// header is prepended per API, `#include "chunk.glsl"` pulls in shared chunks. Sources are
// embedded at build time; a ShaderLibrary given a folder reads that folder instead (reload).
// Compile and link errors throw sinew::Error naming the file and line:
//   "shaders/lit.frag:42: 'uLight' : undeclared identifier"
#include <sinew/engine/context.hpp>
#include <sinew/engine/gl.hpp>

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sinew::engine {

struct EmbeddedShader {
    const char* name;  // relative to shaders/, e.g. "skinning.glsl"
    const char* source;
};

class ShaderLibrary {
public:
    // Empty folder: the sources embedded in the binary. Otherwise files are read from the folder
    // at every build_program call, so editing a file and rebuilding the program reloads it.
    explicit ShaderLibrary(std::filesystem::path folder = {});

    std::string source(std::string_view name) const;  // throws when there is no such shader
    std::string display_name(std::string_view name) const;  // "shaders/x.frag" or the disk path
    const std::filesystem::path& folder() const { return folder_; }

    // The complete stage source: version header, defines, then the file with its includes
    // expanded and #line directives, so compiler messages can be mapped back to files.
    struct Expanded {
        std::string text;
        std::vector<std::string> files;  // source-string number -> display name
    };
    Expanded expand(Api api, std::string_view name, std::string_view defines = {}) const;

private:
    std::filesystem::path folder_;
};

class Program {
public:
    Program() = default;
    Program(ProgramHandle handle, std::string name) : handle_(std::move(handle)), name_(std::move(name)) {}

    std::uint32_t id() const { return handle_.get(); }
    explicit operator bool() const { return bool(handle_); }
    void use() const;
    // glGetUniformLocation: look locations up once, at creation, not per frame.
    std::int32_t uniform(const char* name) const;
    const std::string& name() const { return name_; }

private:
    ProgramHandle handle_;
    std::string name_;
};

struct ProgramDesc {
    std::string_view vertex{};    // e.g. "triangle.vert"
    std::string_view fragment{};  // e.g. "triangle.frag"
    std::string_view defines{};   // extra lines after the header, e.g. "#define SHADOWS 1\n"
    // Varyings captured by transform feedback (interleaved), set before linking.
    std::span<const char* const> feedback_varyings{};
};

Program build_program(const ShaderLibrary& library, Api api, const ProgramDesc& desc);

namespace detail {
std::span<const EmbeddedShader> embedded_shaders();
}

}  // namespace sinew::engine
