// Exports the ABI version symbol but not the manifest, as a hand-rolled registration might.
extern "C" __attribute__((visibility("default"))) int rmpkit_plugin_abi_version() { return 1; }
