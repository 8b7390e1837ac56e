# End-to-end tests of the render command: exit codes, messages and the files it writes.
if(TARGET shapes AND TARGET mesh)
  engine_add_test(cli_tests
    SOURCES cli_test.cpp
    LIBRARIES engine::core engine_test_support
    DEFINITIONS
      RENDER_BINARY="$<TARGET_FILE:render>"
      ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ENGINE_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test-plugins"
      CLI_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/cli"
    DEPENDS render
    LABELS cli
    SHARDS 2)
endif()
