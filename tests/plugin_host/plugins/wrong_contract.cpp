// A plugin built against a future registration contract: version 99. Its register function
// must never run, so it leaves a trace in the environment that the test looks for.
#include <engine/plugin_abi.h>

#include <cstdlib>

namespace {

int registerTypes(EngineRegistrarHandle*, char*, uint32_t) {
    setenv("ENGINE_TEST_REGISTER_CALLED", "wrong_contract", 1);
    return 0;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const EnginePluginDescriptor* ENGINE_PLUGIN_ENTRY(void) {
    static const EnginePluginDescriptor descriptor = {99u, ENGINE_PLUGIN_INTERFACE_ID, "wrong_contract",
                                                      "a plugin of another contract", &registerTypes, nullptr, 0};
    return &descriptor;
}
