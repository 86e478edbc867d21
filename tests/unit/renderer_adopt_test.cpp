// Adopting a game's context (engine::adopt_current_context) on a real headless context: it
// changes nothing unless asked, and what it changed (debug output) comes back when it is gone.
#include <sinew/animation/error.hpp>
#include <sinew/engine/context.hpp>
#include <sinew/platform/context.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

namespace {

using namespace sinew;

void GLAPIENTRY game_callback(GLenum, GLenum, GLuint, GLenum, GLsizei, const GLchar*, const void*) {}

// The game's debug output, as a game would set it up, read back through GL.
struct DebugState {
    void* callback = nullptr;
    void* user = nullptr;
    bool output = false, synchronous = false;
    static DebugState read() {
        DebugState s;
        glGetPointerv(GL_DEBUG_CALLBACK_FUNCTION, &s.callback);
        glGetPointerv(GL_DEBUG_CALLBACK_USER_PARAM, &s.user);
        s.output = glIsEnabled(GL_DEBUG_OUTPUT);
        s.synchronous = glIsEnabled(GL_DEBUG_OUTPUT_SYNCHRONOUS);
        return s;
    }
};

TEST(Context, AdoptingChangesNothingUnlessAskedAndRestoresWhatItChanged) {
    for (const auto api : {engine::Api::gl33, engine::Api::gles30}) {
        engine::ContextDesc desc;
        desc.api = api;
        desc.debug = false;  // the "game's" context, with debug output of its own below
        const auto game = platform::create_headless_context(desc);
        ASSERT_TRUE(epoxy_has_gl_extension("GL_KHR_debug"));
        int user = 0;
        glDebugMessageCallback(game_callback, &user);
        glEnable(GL_DEBUG_OUTPUT);
        glDisable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
        const DebugState before = DebugState::read();
        ASSERT_EQ(before.callback, reinterpret_cast<void*>(&game_callback));
        engine::AdoptDesc plain;
        plain.api = api;
        engine::AdoptDesc debug = plain;
        debug.debug_output = true;
        engine::AdoptDesc wrong = debug;
        wrong.api = api == engine::Api::gl33 ? engine::Api::gles30 : engine::Api::gl33;
        {
            const auto adopted = engine::adopt_current_context(plain);
            const DebugState during = DebugState::read();
            EXPECT_EQ(during.callback, before.callback) << "debug output is opt-in";
            EXPECT_EQ(during.user, before.user);
        }
        {
            const auto adopted = engine::adopt_current_context(debug);
            const DebugState during = DebugState::read();
            EXPECT_NE(during.callback, before.callback) << "asked for, sinew's callback is installed";
            EXPECT_EQ(during.user, static_cast<const void*>(adopted.get()));
            EXPECT_TRUE(during.synchronous);
        }
        const DebugState after = DebugState::read();
        EXPECT_EQ(after.callback, before.callback) << "the game's callback is back";
        EXPECT_EQ(after.user, before.user);
        EXPECT_EQ(after.output, before.output);
        EXPECT_EQ(after.synchronous, before.synchronous);
        // A wrong API is refused before anything is changed.
        EXPECT_THROW(engine::adopt_current_context(wrong), Error);
        EXPECT_EQ(DebugState::read().callback, before.callback);
    }
}

}  // namespace
