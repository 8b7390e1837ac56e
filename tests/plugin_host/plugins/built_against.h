#pragma once

// The entry point ENGINE_PLUGIN defines, but with an interface table of the test's choosing:
// a plugin as if built against headers with other interface versions.
#include <engine/plugin.h>

#define TEST_PLUGIN_BUILT_AGAINST(NAME, REGISTER_FN, ...)                                           \
    extern "C" __attribute__((visibility("default"))) const EnginePluginDescriptor* ENGINE_PLUGIN_ENTRY(void) { \
        static const EnginePluginInterfaceVersion interfaces[] = {__VA_ARGS__};                      \
        static const EnginePluginDescriptor descriptor = {                                          \
            ENGINE_PLUGIN_CONTRACT_VERSION, ENGINE_PLUGIN_INTERFACE_ID, NAME, "a test plugin",      \
            &::engine::detail::registerTrampoline<REGISTER_FN>, interfaces,                         \
            static_cast<uint32_t>(sizeof interfaces / sizeof interfaces[0])};                       \
        return &descriptor;                                                                         \
    }
