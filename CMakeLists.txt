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
find_package(tinyobjloader REQUIRED)
find_package(Threads REQUIRED)
# The viewer: GLFW windows, and OSMesa (Mesa's off-screen llvmpipe) for headless drawing.
# OpenGL functions come through the generated loader in third_party/glad.
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)
# Later capabilities add their packages here: OpenSubdiv (subdivision).
# Solid modelling: CGAL (exact predicates, triangulation, corefinement booleans; header-only)
# and OpenVDB (level sets). OpenVDB's own find module wants Boost.Iostreams' CMake files,
# which Debian's libopenvdb-dev does not pull in; the library and its headers are enough.
find_package(CGAL 5.5 REQUIRED)
find_package(Imath REQUIRED)  # OpenVDB's half type
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
add_library(OpenVDB::openvdb SHARED IMPORTED)
set_target_properties(OpenVDB::openvdb PROPERTIES
  IMPORTED_LOCATION ${OPENVDB_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${OPENVDB_INCLUDE_DIR}
  INTERFACE_LINK_LIBRARIES "TBB::tbb;Imath::Imath")

add_subdirectory(third_party/glad)
add_subdirectory(engine)
add_subdirectory(plugins)
add_subdirectory(tools/terrain-gen)
add_subdirectory(tools/fic)
# Building an application builds every plugin it loads by default.
get_property(engine_shipped_plugins GLOBAL PROPERTY ENGINE_PLUGINS)
add_custom_target(engine_plugins)
if(engine_shipped_plugins)
  add_dependencies(engine_plugins ${engine_shipped_plugins})
endif()
add_dependencies(render engine_plugins)
add_dependencies(viewer engine_plugins)

if(ENGINE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(EngineTest)
  add_subdirectory(tests)
endif()
if(ENGINE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
