// A valid shared library that does not export engine_plugin_entry (nor the entry point of
// contracts before version 6).
extern "C" __attribute__((visibility("default"))) int engine_plugin_entry_v0(void) { return 0; }
