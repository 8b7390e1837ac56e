#pragma once

// A headless OpenGL 3.3 core context through OSMesa (Mesa's llvmpipe on the CPU): no display,
// no window. The backend draws into its own framebuffer objects, so the OSMesa buffer is only
// a minimal surface to make the context current.

#include <memory>

namespace engine::gl {

class OffscreenContext {
public:
    // Creates the context, makes it current on this thread and loads the GL functions.
    // Throws engine::Error if OSMesa cannot create a 3.3 core context.
    OffscreenContext();
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

    void makeCurrent();

private:
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace engine::gl
