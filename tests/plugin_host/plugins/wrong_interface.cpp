// A plugin whose ABI number matches but which implements another interface. Its register
// function must never run, so it leaves a trace in the environment that the test looks for.
#include <engine/plugin_abi.h>

#include <cstdlib>

namespace {

int registerTypes(EngineRegistrarHandle*, char*, uint32_t) {
    setenv("ENGINE_TEST_REGISTER_CALLED", "wrong_interface", 1);
    return 0;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const EnginePluginDescriptor* engine_plugin_entry_v1(void) {
    static const EnginePluginDescriptor descriptor = {ENGINE_PLUGIN_ABI_VERSION, "x", "wrong_interface",
                                                      "a plugin for another host", &registerTypes};
    return &descriptor;
}
