# Tests of the terrain plugin: the generator's statistics and determinism (against the
# plugin's own code in terrain_core), the LOD quadtree, and the plugin's scene-file errors
# (loading build/plugins/terrain.so like the applications do).
file(GLOB TERRAIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(terrain_tests ${TERRAIN_TEST_SOURCES})
target_link_libraries(terrain_tests PRIVATE terrain_core engine::core GTest::gtest_main)
target_include_directories(terrain_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_compile_definitions(terrain_tests PRIVATE
  ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}"
  TERRAIN_GEN_BINARY="$<TARGET_FILE:terrain-gen>"
  TERRAIN_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/terrain")
add_dependencies(terrain_tests engine_plugins terrain-gen)
gtest_discover_tests(terrain_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS terrain)
