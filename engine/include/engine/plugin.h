#pragma once

// What a plugin source file includes to declare its single entry point:
//
//   static void registerTypes(engine::Registrar& r) {
//       r.add<engine::Geometry>("mesh", "triangle mesh from OBJ or PLY", &createMesh);
//   }
//   ENGINE_PLUGIN("mesh", "Triangle meshes from OBJ/MTL and PLY files", registerTypes)

#include <engine/plugin_abi.h>
#include <engine/registry.h>

#include <cstdio>
#include <exception>

namespace engine::detail {

template <void (*Register)(Registrar&)>
int registerTrampoline(EngineRegistrarHandle* handle, char* error, uint32_t errorSize) {
    // Exceptions must not cross the C boundary: they become a message for the host.
    try {
        Register(*reinterpret_cast<Registrar*>(handle));
        return 0;
    } catch (const std::exception& e) {
        std::snprintf(error, errorSize, "%s", e.what());
    } catch (...) {
        std::snprintf(error, errorSize, "unknown exception during registration");
    }
    return 1;
}

}  // namespace engine::detail

// The descriptor carries the interface versions of the headers the plugin is compiled with;
// which of them the host checks follows from what registerFunction registers (and declares
// with Registrar::uses), so nothing here can be forgotten or get out of step.
#define ENGINE_PLUGIN(NAME, DESCRIPTION, REGISTER_FN)                                               \
    extern "C" __attribute__((visibility("default"))) const EnginePluginDescriptor* ENGINE_PLUGIN_ENTRY(void) { \
        static const EnginePluginInterfaceVersion interfaces[] = {ENGINE_PLUGIN_INTERFACE_VERSIONS};  \
        static const EnginePluginDescriptor descriptor = {                                          \
            ENGINE_PLUGIN_CONTRACT_VERSION, ENGINE_PLUGIN_INTERFACE_ID, NAME, DESCRIPTION,          \
            &::engine::detail::registerTrampoline<REGISTER_FN>, interfaces,                         \
            static_cast<uint32_t>(sizeof interfaces / sizeof interfaces[0])};                       \
        return &descriptor;                                                                         \
    }
