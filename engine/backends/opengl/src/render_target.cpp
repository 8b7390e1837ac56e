#include "render_target.h"

#include <engine/error.h>

#include <string>

namespace engine::gl {

void RenderTarget::release() {
    if (!framebuffer) return;
    glDeleteFramebuffers(1, &framebuffer);
    if (colorIsTexture) glDeleteTextures(1, &color);
    else glDeleteRenderbuffers(1, &color);
    glDeleteRenderbuffers(1, &depth);
    framebuffer = color = depth = 0;
}

void RenderTarget::ensure(int w, int h, int s, GLenum format, bool texture) {
    if (framebuffer && w == width && h == height && s == samples && format == colorFormat) return;
    release();
    width = w, height = h, samples = s, colorFormat = format, colorIsTexture = texture;
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    if (texture) {
        glGenTextures(1, &color);
        glBindTexture(GL_TEXTURE_2D, color);
        glTexImage2D(GL_TEXTURE_2D, 0, GLint(format), w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
    } else {
        glGenRenderbuffers(1, &color);
        glBindRenderbuffer(GL_RENDERBUFFER, color);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, format, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    }
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, GL_DEPTH_COMPONENT32F, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("the OpenGL framebuffer of " + std::to_string(w) + "x" + std::to_string(h) + " with " +
                    std::to_string(s) + " samples is incomplete");
}

}  // namespace engine::gl
