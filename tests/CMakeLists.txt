# Helpers for the tests that render scenes (unit tests and golden-image tests).
add_library(engine_test_support STATIC support/render_support.cpp)
target_include_directories(engine_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(engine_test_support PUBLIC engine::core)
target_compile_definitions(engine_test_support PRIVATE
  ENGINE_BINARY_DIR="${PROJECT_BINARY_DIR}"
  ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")

# Engine unit tests: one GoogleTest binary from tests/unit/*.cpp.
file(GLOB ENGINE_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
set(engine_unit_libraries engine::core render_options engine_test_support)
# The CSG library is tested directly as well as through its plugin.
if(TARGET csg_core)
  list(APPEND engine_unit_libraries csg_core)
endif()
engine_add_test(engine_tests
  SOURCES ${ENGINE_UNIT_TEST_SOURCES}
  LIBRARIES ${engine_unit_libraries}
  INCLUDES ${PROJECT_SOURCE_DIR}/engine/src
  DEFINITIONS
    ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ENGINE_BINARY_DIR="${PROJECT_BINARY_DIR}"
    ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}"
  DEPENDS engine_plugins
  ENVIRONMENT "ENGINE_PLUGIN_PATH=${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")

file(GLOB test_subdirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_subdirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
