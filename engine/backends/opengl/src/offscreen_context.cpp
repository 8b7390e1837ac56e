#include "engine_gl/offscreen_context.h"

#include "engine_gl/gl.h"

#include <engine/error.h>

#include <GL/osmesa.h>

#include <vector>

namespace engine::gl {

struct OffscreenContext::State {
    OSMesaContext context = nullptr;
    // The 1x1 surface OSMesa needs to make the context current; drawing goes to FBOs.
    std::vector<unsigned char> surface = std::vector<unsigned char>(4);
};

namespace {

GLADapiproc osmesaLoad(const char* name) { return reinterpret_cast<GLADapiproc>(OSMesaGetProcAddress(name)); }

}  // namespace

OffscreenContext::OffscreenContext() : state_(std::make_unique<State>()) {
    const int attributes[] = {OSMESA_FORMAT,         OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,     0,
                              OSMESA_STENCIL_BITS,   0,
                              OSMESA_PROFILE,        OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3,
                              OSMESA_CONTEXT_MINOR_VERSION, 3,
                              0};
    state_->context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!state_->context)
        throw Error("OSMesa could not create an OpenGL 3.3 core context (is Mesa's libOSMesa with llvmpipe installed?)");
    makeCurrent();
    loadFunctions(osmesaLoad);
}

OffscreenContext::~OffscreenContext() {
    if (state_->context) OSMesaDestroyContext(state_->context);
}

void OffscreenContext::makeCurrent() {
    if (!OSMesaMakeCurrent(state_->context, state_->surface.data(), GL_UNSIGNED_BYTE, 1, 1))
        throw Error("OSMesa could not make its context current");
}

}  // namespace engine::gl
