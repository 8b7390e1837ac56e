# Tests of the 2D animation library (plugins/libs/anim2d), the anim2d command and the morph
# texture plugin: exact identity and translation warps, the morph's ends, the line weights
# against the paper's formulas, sprite placement and compositing against analytic images, and
# located errors for bad line, animation and atlas files.
if(NOT TARGET anim2d OR NOT TARGET morph)
  return()
endif()
set(anim2d_test_sources morph_test.cpp sprites_test.cpp cli_test.cpp texture_test.cpp)
set(anim2d_test_libraries anim2d engine::core)
# The texture is also rendered on a quad, which needs the shapes plugin.
if(TARGET shapes)
  list(APPEND anim2d_test_libraries engine_test_support)
  list(APPEND anim2d_test_sources render_test.cpp)
endif()
engine_add_test(anim2d_tests
  SOURCES ${anim2d_test_sources}
  LIBRARIES ${anim2d_test_libraries}
  INCLUDES ${PROJECT_SOURCE_DIR}/tests/unit
  DEFINITIONS
    ANIM2D_TEST_IMAGES="${PROJECT_SOURCE_DIR}/tests/data/images"
    ANIM2D_BINARY="$<TARGET_FILE:anim2d-tool>"
    ANIM2D_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/anim2d"
    ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}"
  DEPENDS anim2d-tool engine_plugins
  LABELS anim2d)
