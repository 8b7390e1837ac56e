# The simulated-geometry contract (engine/include/engine/simulation.h): stepping, checkpoints,
# determinism, and baking through the render command. The spring-chain test plugin is built
# into its own folder, never into build/plugins, so that no application loads it by default.
engine_add_plugin(test_plugin_spring_chain
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/spring_chain_plugin.cpp
  OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins/spring_chain)
get_property(engine_plugins GLOBAL PROPERTY ENGINE_PLUGINS)
list(REMOVE_ITEM engine_plugins test_plugin_spring_chain)
set_property(GLOBAL PROPERTY ENGINE_PLUGINS ${engine_plugins})

engine_add_test(simulation_tests
  SOURCES simulation_test.cpp simulation_cli_test.cpp
  LIBRARIES engine::core engine_test_support ${CMAKE_DL_LIBS}
  DEFINITIONS
    RENDER_BINARY="$<TARGET_FILE:render>"
    SPRING_CHAIN_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test-plugins/spring_chain"
    SIMULATION_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/simulation"
  DEPENDS render test_plugin_spring_chain
  LABELS simulation
  SHARDS 2)
