# The OpenGL backend and the viewer: agreement with the Embree renderer, backend behaviour,
# and the viewer command (headless and, under Xvfb, in a window).

# Mesa leaks inside its own libraries; under the sanitizer build LeakSanitizer is told to
# ignore exactly those (lsan.supp). Spawned viewers inherit the setting. No effect otherwise.
set(viewer_lsan "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp" CACHE INTERNAL "")
add_library(gl_test_support STATIC gl_support.cpp)
target_include_directories(gl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gl_test_support PUBLIC engine_gl engine::core)
target_compile_definitions(gl_test_support PRIVATE ENGINE_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")

add_executable(viewer_tests agreement_test.cpp backend_test.cpp)
target_link_libraries(viewer_tests PRIVATE gl_test_support engine_test_support viewer_support GTest::gtest_main)
target_compile_definitions(viewer_tests PRIVATE ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(viewer_tests engine_plugins)
gtest_discover_tests(viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS opengl ENVIRONMENT "${viewer_lsan}")

add_executable(viewer_cli_tests viewer_cli_test.cpp)
target_link_libraries(viewer_cli_tests PRIVATE engine::core engine_test_support GTest::gtest_main)
target_compile_definitions(viewer_cli_tests PRIVATE
  VIEWER_BINARY="$<TARGET_FILE:viewer>"
  ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VIEWER_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/viewer")
add_dependencies(viewer_cli_tests viewer)
gtest_discover_tests(viewer_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS opengl ENVIRONMENT "${viewer_lsan}")

add_executable(viewer_window_tests window_test.cpp)
target_link_libraries(viewer_window_tests PRIVATE engine::core engine_test_support GTest::gtest_main)
target_compile_definitions(viewer_window_tests PRIVATE
  VIEWER_BINARY="$<TARGET_FILE:viewer>"
  ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VIEWER_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/viewer")
add_dependencies(viewer_window_tests viewer)
# One at a time: two xvfb-run -a started together can pick the same display number.
gtest_discover_tests(viewer_window_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS xvfb RUN_SERIAL TRUE
  ENVIRONMENT "${viewer_lsan}")
