# Golden-image tests: tests/golden/*.json against tests/golden/references/*.png.
add_executable(golden_tests golden_test.cpp)
target_link_libraries(golden_tests PRIVATE engine::core engine_test_support GTest::gtest_main)
target_compile_definitions(golden_tests PRIVATE ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(golden_tests engine_plugins)
gtest_discover_tests(golden_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS golden)
