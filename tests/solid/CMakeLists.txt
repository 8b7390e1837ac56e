# Tests of solid modelling (docs/solid-modelling.md): the B-rep and its validity checks, level
# sets, CSG to B-rep, the hybrid solid, and csg-info's B-rep report.
file(GLOB SOLID_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(solid_tests ${SOLID_TEST_SOURCES})
target_link_libraries(solid_tests PRIVATE brep solid_vdb solid_csg engine::core engine_test_support nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_compile_definitions(solid_tests PRIVATE
  SOLID_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/solid"
  ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CSG_INFO_BINARY="$<TARGET_FILE:csg-info>")
# Rendering tests load every plugin of the build.
add_dependencies(solid_tests csg-info engine_plugins)
gtest_discover_tests(solid_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS solid ENVIRONMENT "ENGINE_PLUGIN_PATH=${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")
