#pragma once
#include <span>
namespace sinew::engine {
struct EmbeddedShader { const char* name; const char* source; };
namespace detail { std::span<const EmbeddedShader> embedded_shaders(); }
}
