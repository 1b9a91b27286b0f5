# Plugins built only for the loader and configuration tests; kept out of the default plugin folder.
set(RMPKIT_PLUGIN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/rmpkit/test_plugins)
set(RMPKIT_PLUGIN_NO_INSTALL ON)
rmpkit_add_plugin(test_kinds SOURCES test_kinds.cpp)
rmpkit_add_plugin(abi_mismatch SOURCES abi_mismatch.cpp)
target_compile_definitions(rmpkit_plugin_abi_mismatch PRIVATE RMPKIT_PLUGIN_ABI_VERSION_VALUE=999)
rmpkit_add_plugin(duplicate_id SOURCES duplicate_id.cpp)
rmpkit_add_plugin(missing_manifest SOURCES missing_manifest.cpp)
rmpkit_add_plugin(not_a_plugin SOURCES not_a_plugin.cpp)
