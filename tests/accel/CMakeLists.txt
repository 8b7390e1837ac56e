# Tests of the accel plugin (docs/acceleration.md): hits against the Embree accelerator on the
# golden scenes, instances and motion blur; an image against a golden reference; the kd-tree
# against brute force; its keys' errors. The deforming grid comes from tests/motion.
if(TARGET accel AND ENGINE_SCENE_PLUGINS_BUILT)
  engine_add_test(accel_tests
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/accel_test.cpp
    LIBRARIES accel_core engine::core engine_test_support
    INCLUDES ${PROJECT_SOURCE_DIR}/tests/golden
    DEFINITIONS
      ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}"
      DEFORMING_PLUGIN="$<TARGET_FILE:test_plugin_deforming>"
    DEPENDS engine_plugins test_plugin_deforming
    LABELS accel)
endif()
