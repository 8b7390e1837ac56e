// A plugin whose contract version matches but which is a plugin of another host. Its register
// function must never run, so it leaves a trace in the environment that the test looks for.
#include <engine/plugin_abi.h>

#include <cstdlib>

namespace {

int registerTypes(EngineRegistrarHandle*, char*, uint32_t) {
    setenv("ENGINE_TEST_REGISTER_CALLED", "wrong_interface", 1);
    return 0;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const EnginePluginDescriptor* ENGINE_PLUGIN_ENTRY(void) {
    static const EnginePluginDescriptor descriptor = {ENGINE_PLUGIN_CONTRACT_VERSION, "x", "wrong_interface",
                                                      "a plugin for another host", &registerTypes, nullptr, 0};
    return &descriptor;
}
