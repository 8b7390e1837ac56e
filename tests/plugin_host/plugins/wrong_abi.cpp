// A plugin built against a future engine: ABI version 99. Its register function must never
// run, so it leaves a trace in the environment that the test looks for.
#include <engine/plugin_abi.h>

#include <cstdlib>

namespace {

int registerTypes(EngineRegistrarHandle*, char*, uint32_t) {
    setenv("ENGINE_TEST_REGISTER_CALLED", "wrong_abi", 1);
    return 0;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const EnginePluginDescriptor* engine_plugin_entry_v1(void) {
    static const EnginePluginDescriptor descriptor = {99u, ENGINE_PLUGIN_INTERFACE_ID, "wrong_abi",
                                                      "a plugin from another ABI", &registerTypes};
    return &descriptor;
}
