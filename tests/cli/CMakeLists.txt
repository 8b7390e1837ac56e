# End-to-end tests of the render command: exit codes, messages and the files it writes.
add_executable(cli_tests cli_test.cpp)
target_link_libraries(cli_tests PRIVATE engine::core engine_test_support GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  RENDER_BINARY="$<TARGET_FILE:render>"
  ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CLI_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/cli")
add_dependencies(cli_tests render)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
