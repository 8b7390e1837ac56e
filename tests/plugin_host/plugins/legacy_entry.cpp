// A plugin of an engine before contract version 6, which named its entry point
// engine_plugin_entry_v1 (and whose descriptor this engine cannot read). Never called.
#include <cstdlib>

extern "C" __attribute__((visibility("default"))) const void* engine_plugin_entry_v1(void) {
    setenv("ENGINE_TEST_REGISTER_CALLED", "legacy_entry", 1);
    return nullptr;
}
