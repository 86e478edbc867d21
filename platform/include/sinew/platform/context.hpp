#pragma once
// Contexts sinew makes itself, for the samples, the sinew command, the tests and games that
// want them: headless EGL (no window, no display) and a GLFW window, OpenGL 3.3 core or
// OpenGL ES 3.0. sinew::engine makes no context and no window; a game with its own context
// uses engine::adopt_current_context instead and never links this.
#include <sinew/engine/context.hpp>

#include <memory>

namespace sinew::platform {

// Headless: EGL on Mesa's surfaceless platform, else an EGL device, else the default display
// with a pbuffer. Throws sinew::Error with one line naming what is missing.
std::unique_ptr<engine::Context> create_headless_context(const engine::ContextDesc& desc);
// A GLFW window (needs a display); Context::window() gives it. Throws sinew::Error when none
// can be opened.
std::unique_ptr<engine::Context> create_window_context(const engine::ContextDesc& desc);

}  // namespace sinew::platform
