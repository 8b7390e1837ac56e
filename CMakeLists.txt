cmake_minimum_required(VERSION 3.25)
project(fractal_engine VERSION 0.1.0 LANGUAGES C CXX)

# A scene-graph rendering engine whose capabilities are plugins (see README.md).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ENGINE_WERROR "Treat compiler warnings as errors" OFF)
option(ENGINE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ENGINE_BUILD_TESTS "Build the test suite" ON)
option(ENGINE_BUILD_BENCHMARKS "Build the benchmarks in bench/" ON)
# A build of the fuzz targets alone (tests/fuzz, docs/testing.md "Fuzzing"; tools/fuzz makes it
# in build-fuzz): clang, every target instrumented for libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer; `cmake --build build-fuzz --target fuzz_targets` builds only
# what the targets need. The test suite and the benchmarks are left out.
option(ENGINE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
set(ENGINE_FUZZ_RUNTIME "" CACHE FILEPATH
  "With ENGINE_FUZZ: a shared library holding libFuzzer (without its main) and the sanitizer runtimes, linked instead of clang's own (-fsanitize=fuzzer, Debian's libclang-rt-14-dev)")
if(ENGINE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ENGINE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang, or use tools/fuzz")
endif()
if(ENGINE_FUZZ AND ENGINE_SANITIZE)
  message(FATAL_ERROR "ENGINE_FUZZ brings its own sanitizers: leave ENGINE_SANITIZE off")
endif()

# Every binary lands in build/bin, every plugin in build/plugins: the binaries find
# their plugins at ../plugins relative to themselves.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(ENGINE_PLUGIN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CompilerSettings)
include(EnginePlugin)

find_package(embree 3.13 REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian 12's OpenImageIO config lists /usr/include/opencv4 as an include folder although
# libopenimageio-dev does not depend on OpenCV; drop folders that do not exist so that a
# machine without OpenCV can configure.
foreach(oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${oiio_target})
    get_target_property(oiio_includes ${oiio_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(oiio_includes)
      set(oiio_existing_includes)
      foreach(dir ${oiio_includes})
        if(EXISTS "${dir}")
          list(APPEND oiio_existing_includes "${dir}")
        endif()
      endforeach()
      set_target_properties(${oiio_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${oiio_existing_includes}")
    endif()
  endif()
endforeach()
find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
# The viewer: GLFW windows, and OSMesa (Mesa's off-screen llvmpipe) for headless drawing.
# OpenGL functions come through the generated loader in third_party/glad.
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)
# Only the engine core's own packages are found here; each plugin and each library of
# plugins/libs finds its own (CGAL, OpenVDB, tinyobjloader...) in its CMakeLists.txt, so that a
# build without a plugin does not need its packages (docs/plugins.md, "Build options").

add_subdirectory(third_party/glad)
add_subdirectory(engine)
add_subdirectory(plugins)
# Tools on the plugins' libraries, where those are built.
set(engine_tool_dirs)
if(TARGET terrain_generator)
  list(APPEND engine_tool_dirs tools/terrain-gen)
endif()
if(TARGET csg_brep)
  list(APPEND engine_tool_dirs tools/csg-info)
endif()
if(TARGET fic)
  list(APPEND engine_tool_dirs tools/fic)
endif()
if(TARGET anim2d)
  list(APPEND engine_tool_dirs tools/anim2d)
endif()
add_subdirectory(tools/command_line)  # what the tools share: target tool_command_line
foreach(dir ${engine_tool_dirs})
  add_subdirectory(${dir})
endforeach()
# No plugin, library or tool uses another plugin's folder (docs/plugins.md).
engine_check_plugin_isolation(plugins ${engine_tool_dirs})
# Building an application builds every plugin it loads by default.
get_property(engine_shipped_plugins GLOBAL PROPERTY ENGINE_PLUGINS)
add_custom_target(engine_plugins)
if(engine_shipped_plugins)
  add_dependencies(engine_plugins ${engine_shipped_plugins})
endif()
add_dependencies(render engine_plugins)
add_dependencies(viewer engine_plugins)

if(ENGINE_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(ENGINE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(EngineTest)
  add_subdirectory(tests)
endif()
if(ENGINE_BUILD_BENCHMARKS AND NOT ENGINE_FUZZ)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
