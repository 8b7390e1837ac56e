# Golden images of the OpenGL backend: tests/golden/*.json against tests/golden-gl/references/*.png.
add_executable(gl_golden_tests gl_golden_test.cpp)
target_link_libraries(gl_golden_tests PRIVATE gl_test_support engine_test_support GTest::gtest_main)
target_compile_definitions(gl_golden_tests PRIVATE ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(gl_golden_tests engine_plugins)
gtest_discover_tests(gl_golden_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS opengl
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/viewer/lsan.supp")
