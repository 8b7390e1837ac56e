# Engine unit tests: one GoogleTest binary from tests/unit/*.cpp.
file(GLOB ENGINE_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(engine_tests ${ENGINE_UNIT_TEST_SOURCES})
target_link_libraries(engine_tests PRIVATE engine::core GTest::gtest_main)
target_include_directories(engine_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_compile_definitions(engine_tests PRIVATE
  ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ENGINE_BINARY_DIR="${PROJECT_BINARY_DIR}"
  ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")
# Tests load the shipped plugins from build/plugins, so those must be built first. (Read here,
# before tests/plugin_host adds its test plugins to the same property and removes them again.)
get_property(engine_shipped_plugins GLOBAL PROPERTY ENGINE_PLUGINS)
if(engine_shipped_plugins)
  add_dependencies(engine_tests ${engine_shipped_plugins})
endif()
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ENGINE_PLUGIN_PATH=${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")

file(GLOB test_subdirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_subdirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
