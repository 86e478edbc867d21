#include <sinew/animation/error.hpp>
#include <sinew/engine/shader.hpp>

#include <epoxy/gl.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

namespace sinew::engine {

ShaderLibrary::ShaderLibrary(std::filesystem::path folder) : folder_(std::move(folder)) {}

std::string ShaderLibrary::display_name(std::string_view name) const {
    return folder_.empty() ? "shaders/" + std::string(name) : (folder_ / std::string(name)).string();
}

std::string ShaderLibrary::source(std::string_view name) const {
    if (folder_.empty()) {
        for (const auto& s : detail::embedded_shaders())
            if (name == s.name) return s.source;
        throw Error(display_name(name) + ": no such shader");
    }
    std::ifstream in(folder_ / std::string(name), std::ios::binary);
    if (!in) throw Error(display_name(name) + ": cannot read the shader file");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

namespace {

std::string_view version_header(Api api) {
    if (api == Api::gl33) return "#version 330 core\n";
    // GLSL ES has no default precision for floats in fragment shaders, nor for these samplers.
    return "#version 300 es\n"
           "precision highp float;\n"
           "precision highp int;\n"
           "precision highp sampler2DArray;\n"
           "precision highp sampler2DShadow;\n"
           "precision highp sampler2DArrayShadow;\n"
           "#define SINEW_GLES 1\n";
}

void expand_into(const ShaderLibrary& library, std::string_view name, ShaderLibrary::Expanded& out, int depth) {
    if (depth > 16) throw Error(library.display_name(name) + ": #include nested too deep (a cycle?)");
    const int index = int(out.files.size());
    out.files.push_back(library.display_name(name));
    const std::string text = library.source(name);
    std::istringstream lines(text);
    std::string line;
    int number = 0;
    out.text += "#line 1 " + std::to_string(index) + "\n";
    static const std::regex include_pattern(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
    while (std::getline(lines, line)) {
        ++number;
        std::smatch match;
        if (std::regex_match(line, match, include_pattern)) {
            expand_into(library, match[1].str(), out, depth + 1);
            out.text += "#line " + std::to_string(number + 1) + " " + std::to_string(index) + "\n";
        } else {
            out.text += line;
            out.text += '\n';
        }
    }
}

// Compiler logs say "0:12(5): error: ..." (Mesa) or "0(12) : error ..." (others): the first
// number is the source-string number set by #line, mapped back to a file here. The line named
// is the log's first error (a warning before it is not the cause), or its first line when no
// line says error.
std::string map_log(const std::string& log, const std::vector<std::string>& files, const std::string& fallback) {
    static const std::regex mesa(R"(^\s*(\d+):(\d+)\(\d+\):\s*(?:error:|warning:)?\s*(.*)$)");
    static const std::regex other(R"(^\s*(?:ERROR:\s*)?(\d+)[:(](\d+)\)?\s*:?\s*(?:error\s*:?)?\s*(.*)$)");
    std::istringstream lines(log);
    std::string line, first, first_error;
    int messages = 0;
    while (std::getline(lines, line)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        ++messages;
        if (!first_error.empty()) continue;
        std::string lower = line;
        for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
        const bool error = lower.find("error") != std::string::npos;
        if (!first.empty() && !error) continue;
        std::smatch m;
        std::string text;
        if (std::regex_match(line, m, mesa) || std::regex_match(line, m, other)) {
            const std::size_t file = std::stoul(m[1].str());
            const std::string name = file < files.size() ? files[file] : fallback;
            text = name + ":" + m[2].str() + ": " + m[3].str();
        } else {
            text = fallback + ": " + line;
        }
        if (first.empty()) first = text;
        if (error) first_error = text;
    }
    // The rest usually follow from the cause, so they are only counted.
    std::string result = first_error.empty() ? first : first_error;
    if (messages > 1) result += " (and " + std::to_string(messages - 1) + " more)";
    return result.empty() ? fallback + ": compilation failed with no log" : result;
}

ShaderHandle compile(GLenum stage, const ShaderLibrary::Expanded& source) {
    ShaderHandle shader(glCreateShader(stage));
    const char* text = source.text.c_str();
    glShaderSource(shader.get(), 1, &text, nullptr);
    glCompileShader(shader.get());
    GLint ok = GL_FALSE;
    glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
    if (!ok) {
        GLint length = 0;
        glGetShaderiv(shader.get(), GL_INFO_LOG_LENGTH, &length);
        std::string log(std::size_t(std::max(length, 1)), '\0');
        glGetShaderInfoLog(shader.get(), GLsizei(log.size()), nullptr, log.data());
        log.resize(std::strlen(log.c_str()));
        throw Error(map_log(log, source.files, source.files.front()));
    }
    return shader;
}

}  // namespace

ShaderLibrary::Expanded ShaderLibrary::expand(Api api, std::string_view name, std::string_view defines) const {
    Expanded out;
    out.text = version_header(api);
    out.text += defines;
    if (!defines.empty() && defines.back() != '\n') out.text += '\n';
    expand_into(*this, name, out, 0);
    return out;
}

void Program::use() const { glUseProgram(handle_.get()); }

std::int32_t Program::uniform(const char* name) const {
    return handle_ ? glGetUniformLocation(handle_.get(), name) : -1;  // -1: GL's "no such uniform"
}

Program build_program(const ShaderLibrary& library, Api api, const ProgramDesc& desc) {
    const auto vertex = compile(GL_VERTEX_SHADER, library.expand(api, desc.vertex, desc.defines));
    const auto fragment = compile(GL_FRAGMENT_SHADER, library.expand(api, desc.fragment, desc.defines));
    ProgramHandle program(glCreateProgram());
    glAttachShader(program.get(), vertex.get());
    glAttachShader(program.get(), fragment.get());
    if (!desc.feedback_varyings.empty())
        glTransformFeedbackVaryings(program.get(), GLsizei(desc.feedback_varyings.size()),
                                    desc.feedback_varyings.data(), GL_INTERLEAVED_ATTRIBS);
    glLinkProgram(program.get());
    GLint ok = GL_FALSE;
    glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
    const std::string name = library.display_name(desc.vertex) + " + " + library.display_name(desc.fragment);
    if (!ok) {
        GLint length = 0;
        glGetProgramiv(program.get(), GL_INFO_LOG_LENGTH, &length);
        std::string log(std::size_t(std::max(length, 1)), '\0');
        glGetProgramInfoLog(program.get(), GLsizei(log.size()), nullptr, log.data());
        log.resize(std::strlen(log.c_str()));
        for (auto& c : log)
            if (c == '\n') c = ' ';
        throw Error(name + ": link failed: " + log);
    }
    glDetachShader(program.get(), vertex.get());
    glDetachShader(program.get(), fragment.get());
    return Program(std::move(program), name);
}

}  // namespace sinew::engine
