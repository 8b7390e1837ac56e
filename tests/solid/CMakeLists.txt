# Tests of solid modelling (docs/solid-modelling.md): the B-rep and its validity checks.
file(GLOB SOLID_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(solid_tests ${SOLID_TEST_SOURCES})
target_link_libraries(solid_tests PRIVATE brep solid_vdb solid_csg engine::core GTest::gtest_main)
target_compile_definitions(solid_tests PRIVATE
  SOLID_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/solid")
gtest_discover_tests(solid_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS solid)
