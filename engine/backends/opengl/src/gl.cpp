#include "engine_gl/gl.h"

#include <engine/error.h>

#include <iostream>
#include <utility>

namespace engine::gl {

namespace {

// The first error KHR_debug reported since the last checkErrors(). The callback runs inside
// the driver, so it only records: exceptions must not unwind through the driver's frames.
thread_local std::string debugError;

#ifndef NDEBUG
void GLAD_API_PTR onDebugMessage(GLenum, GLenum type, GLuint, GLenum severity, GLsizei, const GLchar* message,
                                 const void*) {
    if (type == GL_DEBUG_TYPE_ERROR) {
        if (debugError.empty()) debugError = message;
    } else if (severity == GL_DEBUG_SEVERITY_HIGH || severity == GL_DEBUG_SEVERITY_MEDIUM) {
        std::cerr << "viewer: OpenGL: " << message << "\n";
    }
}
#endif

}  // namespace

void loadFunctions(GLADloadfunc load) {
    const int version = gladLoadGL(load);
    if (version == 0) throw Error("could not load the OpenGL functions of the current context");
    if (GLAD_VERSION_MAJOR(version) < 3 || (GLAD_VERSION_MAJOR(version) == 3 && GLAD_VERSION_MINOR(version) < 3))
        throw Error("OpenGL 3.3 core or later is needed; the context has " + contextDescription());
#ifndef NDEBUG
    // Synchronous output reports each error from inside the failing call, with the
    // driver's explanation, for the next checkErrors() to throw.
    if (GLAD_GL_KHR_debug) {
        glEnable(GL_DEBUG_OUTPUT);
        glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
        glDebugMessageCallback(onDebugMessage, nullptr);
    }
#endif
}

std::string contextDescription() {
    const auto text = [](GLenum name) {
        const GLubyte* value = glGetString(name);
        return value ? std::string(reinterpret_cast<const char*>(value)) : std::string("?");
    };
    return text(GL_VERSION) + ", " + text(GL_RENDERER);
}

void checkErrors(const char* what) {
    const GLenum error = glGetError();
    std::string detail = std::exchange(debugError, {});
    if (error == GL_NO_ERROR && detail.empty()) return;
    std::string name;
    switch (error) {
        case GL_INVALID_ENUM: name = "GL_INVALID_ENUM"; break;
        case GL_INVALID_VALUE: name = "GL_INVALID_VALUE"; break;
        case GL_INVALID_OPERATION: name = "GL_INVALID_OPERATION"; break;
        case GL_INVALID_FRAMEBUFFER_OPERATION: name = "GL_INVALID_FRAMEBUFFER_OPERATION"; break;
        case GL_OUT_OF_MEMORY: name = "GL_OUT_OF_MEMORY"; break;
        case GL_NO_ERROR: name = "debug error"; break;
        default: name = "error " + std::to_string(error);
    }
    // Drain the rest so that the next check reports its own pass.
    while (glGetError() != GL_NO_ERROR) {
    }
    throw Error(std::string("OpenGL ") + name + " in " + what + (detail.empty() ? "" : ": " + detail));
}

}  // namespace engine::gl
