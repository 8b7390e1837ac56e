# Golden images of the OpenGL backend: tests/golden/*.json against tests/golden-gl/references/*.png.
if(ENGINE_SCENE_PLUGINS_BUILT)
  engine_add_test(gl_golden_tests
    SOURCES gl_golden_test.cpp
    LIBRARIES gl_test_support engine_test_support
    DEFINITIONS ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEPENDS engine_plugins
    LABELS opengl
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${ENGINE_TEST_LSAN_SUPPRESSIONS}")
endif()
