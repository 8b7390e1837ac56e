# Tests of the terrain plugin: the generator's statistics and determinism (against the
# plugin's own code: terrain_core and the terrain_generator library it links), the LOD
# quadtree, and the plugin's scene-file errors (loading build/plugins/terrain.so like the
# applications do).
if(TARGET terrain)
  file(GLOB TERRAIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  engine_add_test(terrain_tests
    SOURCES ${TERRAIN_TEST_SOURCES}
    LIBRARIES terrain_core engine::core
    INCLUDES ${PROJECT_SOURCE_DIR}/tests/unit
    DEFINITIONS
      ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}"
      TERRAIN_GEN_BINARY="$<TARGET_FILE:terrain-gen>"
      TERRAIN_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/terrain"
    DEPENDS engine_plugins terrain-gen
    LABELS terrain
    SHARDS 2)
endif()
