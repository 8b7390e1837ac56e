# Deliberately broken plugins (and one good one) for tests/unit/plugin_host_test.cpp. Each is
# built into its own folder under build/test-plugins/, never into build/plugins, so that no
# application ever loads them by default and each test can load exactly one folder.
set(ENGINE_TEST_PLUGIN_CASES
  good             # registers two types cleanly
  other_good       # a second clean plugin, for a search path of two folders
  no_entry         # exports no engine_plugin_entry
  legacy_entry     # exports the entry point of contracts before 6, engine_plugin_entry_v1
  wrong_contract   # descriptor with contract_version 99
  wrong_interface  # descriptor with interface "x"
  duplicate_self   # registers the same type twice
  duplicate_good   # registers a type that "good" already registers
  throws           # register function throws
  # Interface versions (built_against.h gives each its own table):
  other_geometry_version  # a geometry built against another geometry interface
  texture_other_geometry  # a texture built against another geometry interface: accepted
  uses_other_texture      # a material that uses textures, built against another texture interface
  several_other_versions  # three interfaces at other versions, one matching
  unstated_interfaces     # a table without the light, and an extension the engine lacks
)
set(test_plugin_targets)
foreach(case ${ENGINE_TEST_PLUGIN_CASES})
  engine_add_plugin(test_plugin_${case}
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/plugins/${case}.cpp
    OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins/${case})
  list(APPEND test_plugin_targets test_plugin_${case})
endforeach()
# ENGINE_PLUGINS lists the plugins the applications ship with; test plugins are not among them.
get_property(engine_plugins GLOBAL PROPERTY ENGINE_PLUGINS)
list(REMOVE_ITEM engine_plugins ${test_plugin_targets})
set_property(GLOBAL PROPERTY ENGINE_PLUGINS ${engine_plugins})

# A file that has the name of a plugin but is not a shared library.
file(WRITE ${CMAKE_BINARY_DIR}/test-plugins/not_a_library/bad.so "this is not an ELF file\n")

add_dependencies(engine_tests ${test_plugin_targets})
