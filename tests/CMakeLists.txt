# What LeakSanitizer ignores in the sanitizer pass (leaks in system libraries): tests that meet
# such leaks set LSAN_OPTIONS=suppressions=${ENGINE_TEST_LSAN_SUPPRESSIONS}, and the programs
# they spawn inherit it. No effect outside the sanitizer build.
set(ENGINE_TEST_LSAN_SUPPRESSIONS ${CMAKE_CURRENT_SOURCE_DIR}/support/lsan.supp)

# Helpers for the tests that render scenes (unit tests and golden-image tests).
add_library(engine_test_support STATIC support/render_support.cpp)
target_include_directories(engine_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(engine_test_support PUBLIC engine::core)
target_compile_definitions(engine_test_support PRIVATE
  ENGINE_BINARY_DIR="${PROJECT_BINARY_DIR}"
  ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")

# Tests that need a plugin or a library are added only when it is built (docs/plugins.md,
# "Build options"). The suites that render the shared scenes (tests/golden, scenes/) use the
# shapes, mesh, csg, terrain and character plugins all together.
if(TARGET shapes AND TARGET mesh AND TARGET csg AND TARGET terrain AND TARGET character)
  set(ENGINE_SCENE_PLUGINS_BUILT TRUE)
else()
  set(ENGINE_SCENE_PLUGINS_BUILT FALSE)
  message(STATUS "Tests: the golden, viewer and command tests need the shapes, mesh, csg, terrain and character plugins; left out")
endif()

# Engine unit tests: one GoogleTest binary from tests/unit/*.cpp, less those whose plugin or
# library is not built.
file(GLOB ENGINE_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
set(engine_unit_libraries engine::core render_options engine_test_support)
# The CSG library is tested directly as well as through its plugin.
if(TARGET csg_core AND TARGET csg AND TARGET shapes)
  list(APPEND engine_unit_libraries csg_core)
else()
  list(REMOVE_ITEM ENGINE_UNIT_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/csg_test.cpp
                                            ${CMAKE_CURRENT_SOURCE_DIR}/unit/csg_grouping_test.cpp)
endif()
if(NOT TARGET mesh)
  list(REMOVE_ITEM ENGINE_UNIT_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/mesh_test.cpp)
endif()
if(NOT TARGET shapes)
  list(REMOVE_ITEM ENGINE_UNIT_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/shapes_test.cpp
                                            ${CMAKE_CURRENT_SOURCE_DIR}/unit/render_checks_test.cpp)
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
  SHARDS 4
  ENVIRONMENT "ENGINE_PLUGIN_PATH=${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")

file(GLOB test_subdirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_subdirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
