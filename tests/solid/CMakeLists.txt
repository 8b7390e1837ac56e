# Tests of solid modelling (docs/solid-modelling.md): the B-rep and its validity checks, level
# sets, CSG to B-rep, the hybrid solid, and csg-info's B-rep report.
file(GLOB SOLID_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Rendering tests load every plugin of the build.
engine_add_test(solid_tests
  SOURCES ${SOLID_TEST_SOURCES}
  LIBRARIES brep solid_vdb solid_csg engine::core engine_test_support nlohmann_json::nlohmann_json
  DEFINITIONS
    SOLID_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/solid"
    ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CSG_INFO_BINARY="$<TARGET_FILE:csg-info>"
  DEPENDS csg-info engine_plugins
  LABELS solid
  ENVIRONMENT "ENGINE_PLUGIN_PATH=${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")
