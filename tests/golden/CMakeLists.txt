# Golden-image tests: tests/golden/*.json against tests/golden/references/*.png, and the
# harness test of the comparison itself.
if(ENGINE_SCENE_PLUGINS_BUILT)
  engine_add_test(golden_tests
    SOURCES golden_test.cpp harness_test.cpp limits_measurement.cpp
    LIBRARIES engine::core engine_test_support
    DEFINITIONS ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEPENDS engine_plugins
    LABELS golden
    SHARDS 4)
endif()
