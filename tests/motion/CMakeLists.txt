# Deforming meshes (Embree refit) and motion blur (render.shutter). The deforming test geometry
# is a plugin of its own, built into build/test-plugins/deforming, never into build/plugins, so
# that no application loads it.
engine_add_plugin(test_plugin_deforming
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/plugins/deforming_grid.cpp
  OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins/deforming)
get_property(engine_plugins GLOBAL PROPERTY ENGINE_PLUGINS)
list(REMOVE_ITEM engine_plugins test_plugin_deforming)
set_property(GLOBAL PROPERTY ENGINE_PLUGINS ${engine_plugins})

engine_add_test(motion_tests
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/motion_test.cpp
  LIBRARIES engine::core engine_test_support
  DEFINITIONS
    SHAPES_PLUGIN="$<TARGET_FILE:shapes>"
    DEFORMING_PLUGIN="$<TARGET_FILE:test_plugin_deforming>"
  DEPENDS shapes test_plugin_deforming)
