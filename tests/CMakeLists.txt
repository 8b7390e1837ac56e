# Helpers for the tests that render scenes (unit tests and golden-image tests).
add_library(engine_test_support STATIC support/render_support.cpp)
target_include_directories(engine_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(engine_test_support PUBLIC engine::core)
target_compile_definitions(engine_test_support PRIVATE
  ENGINE_BINARY_DIR="${PROJECT_BINARY_DIR}"
  ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")

# Engine unit tests: one GoogleTest binary from tests/unit/*.cpp.
file(GLOB ENGINE_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(engine_tests ${ENGINE_UNIT_TEST_SOURCES})
target_link_libraries(engine_tests PRIVATE engine::core render_options engine_test_support GTest::gtest_main)
target_include_directories(engine_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_compile_definitions(engine_tests PRIVATE
  ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ENGINE_BINARY_DIR="${PROJECT_BINARY_DIR}"
  ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")
add_dependencies(engine_tests engine_plugins)
# The CSG library is tested directly as well as through its plugin.
if(TARGET csg_core)
  target_link_libraries(engine_tests PRIVATE csg_core)
endif()
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ENGINE_PLUGIN_PATH=${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")

file(GLOB test_subdirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_subdirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
