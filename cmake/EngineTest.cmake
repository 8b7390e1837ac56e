# engine_add_test(NAME SOURCES src...
#                 [LIBRARIES lib...] [INCLUDES dir...] [DEFINITIONS def...] [DEPENDS target...]
#                 [LABELS label...] [ENVIRONMENT VAR=value...] [RUN_SERIAL] [SHARDS n])
#
# A GoogleTest binary (linked with gtest_main) with the labels tools/run-tests and `ctest -L`
# select by and the environment it runs in. DEPENDS names what the tests run or load
# (applications, engine_plugins) so that it is built first.
#
# CTest runs the binary as SHARDS processes (default 1), NAME/0 .. NAME/<n-1>, each the
# GoogleTest shard of that index (GTEST_TOTAL_SHARDS, GTEST_SHARD_INDEX), so that `-j` spreads a
# big binary over the cores. Whole shards rather than a process per case: a process that loads
# the engine and its plugins takes most of a second to start under AddressSanitizer, which
# over five hundred cases was a third of the sanitizer pass. With ENGINE_TEST_PER_CASE=ON
# every case is a CTest test of its own instead (`ctest -R Suite.Case`); either way
# `build/bin/NAME --gtest_filter=Suite.Case` runs one case.
option(ENGINE_TEST_PER_CASE "Register every GoogleTest case as a CTest test of its own" OFF)

# Test code is compiled to build fast: it was half of the build at -O3, most of it GoogleTest's
# macros, while the engine and plugins under test keep the build's optimisation.
set(ENGINE_TEST_COMPILE_OPTIONS -Og)

# The headers nearly every test reads, parsed once for the whole suite instead of once per test
# binary (each binary's own precompiled header took 11 s of processor time in Release, eighteen
# times over). Their owner is a trivial program that needs nothing built before it, so that the
# header is ready early; every test compiles with the same flags as it (GCC rejects a header made
# with other code-generation options), and the tests' definitions (paths) do not appear in these
# headers.
set(engine_test_headers_main ${CMAKE_BINARY_DIR}/engine_test_headers.cpp)
file(CONFIGURE OUTPUT ${engine_test_headers_main} CONTENT "int main() { return 0; }\n")
add_executable(engine_test_headers ${engine_test_headers_main})
target_compile_options(engine_test_headers PRIVATE ${ENGINE_TEST_COMPILE_OPTIONS})
target_include_directories(engine_test_headers PRIVATE ${PROJECT_SOURCE_DIR}/engine/include)
target_link_libraries(engine_test_headers PRIVATE glm::glm GTest::gtest)
target_precompile_headers(engine_test_headers PRIVATE
  <gtest/gtest.h> <engine/scene.h> <engine/image.h> <engine/properties.h> <engine/registry.h>
  <algorithm> <cmath> <filesystem> <fstream> <memory> <string> <vector>)

function(engine_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "RUN_SERIAL" "SHARDS" "SOURCES;LIBRARIES;INCLUDES;DEFINITIONS;DEPENDS;LABELS;ENVIRONMENT")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "engine_add_test(${name}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_SHARDS)
    set(arg_SHARDS 1)
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_compile_options(${name} PRIVATE ${ENGINE_TEST_COMPILE_OPTIONS})
  target_precompile_headers(${name} REUSE_FROM engine_test_headers)
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} GTest::gtest_main)
  # The helpers every kind of test may use (tests/support: processes, goldens, expectations).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  if(arg_INCLUDES)
    target_include_directories(${name} PRIVATE ${arg_INCLUDES})
  endif()
  if(arg_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${arg_DEFINITIONS})
  endif()
  if(arg_DEPENDS)
    add_dependencies(${name} ${arg_DEPENDS})
  endif()
  set(properties)
  if(arg_LABELS)
    list(APPEND properties LABELS "${arg_LABELS}")
  endif()
  if(arg_RUN_SERIAL)
    list(APPEND properties RUN_SERIAL TRUE)
  endif()

  if(ENGINE_TEST_PER_CASE)
    if(arg_ENVIRONMENT)
      list(APPEND properties ENVIRONMENT "${arg_ENVIRONMENT}")
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
    return()
  endif()
  math(EXPR last_shard "${arg_SHARDS} - 1")
  foreach(shard RANGE ${last_shard})
    set(test ${name}/${shard})
    add_test(NAME ${test} COMMAND ${name})
    set(environment GTEST_TOTAL_SHARDS=${arg_SHARDS} GTEST_SHARD_INDEX=${shard} ${arg_ENVIRONMENT})
    set_tests_properties(${test} PROPERTIES ${properties} ENVIRONMENT "${environment}")
  endforeach()
endfunction()
