#pragma once

#include "engine_gl/gl.h"

namespace engine::gl {

// A framebuffer with a colour and a depth attachment, multisampled or not.
struct RenderTarget {
    GLuint framebuffer = 0, color = 0, depth = 0;
    int width = 0, height = 0, samples = 0;
    GLenum colorFormat = GL_RGBA16F;
    bool colorIsTexture = false;

    RenderTarget() = default;
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;
    ~RenderTarget() { release(); }

    void release();
    // (Re)allocates for the size; a texture colour attachment is single-sampled.
    void ensure(int w, int h, int s, GLenum format, bool texture);
};

}  // namespace engine::gl
