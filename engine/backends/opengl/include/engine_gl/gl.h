#pragma once

// The OpenGL backend's access to OpenGL: the glad loader (third_party/glad), loaded for the
// context current on the calling thread, whichever made it (a GLFW window or OSMesa).

#include <glad/gl.h>

#include <string>

namespace engine::gl {

// Loads every OpenGL 3.3 core function through `load` for the current context. Throws
// engine::Error if the context is older than 3.3. In debug builds (NDEBUG unset) it also
// turns on KHR_debug output where the context has it: GL errors then throw at the call.
void loadFunctions(GLADloadfunc load);

// "4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
std::string contextDescription();

// Throws engine::Error naming `what` and the error if glGetError reports one. Cheap enough
// to call after each pass; KHR_debug in debug builds pinpoints the call itself.
void checkErrors(const char* what);

}  // namespace engine::gl
