# subdivision: Catmull-Clark subdivision of polygon cages through OpenSubdiv's Far layer
# (include <subdivision/subdivision.h>; docs/subdivision.md). Always built, so that the mesh and
# character plugins need no conditions: without OpenSubdiv it is built with
# subdivision_unavailable.cpp, and a scene's "subdivision" key is an error at the key.
# Debian's OpenSubdivConfig.cmake names static libraries the package does not ship, so the
# headers and osdCPU are found directly. ENGINE_WITH_OPENSUBDIV=OFF builds without it, as on a
# machine that lacks it (tests/configure checks that this configures).
option(ENGINE_WITH_OPENSUBDIV "Subdivision surfaces through OpenSubdiv (libosd-dev)" ON)
if(ENGINE_WITH_OPENSUBDIV)
  find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/far/topologyRefiner.h)
  find_library(OPENSUBDIV_CPU_LIBRARY osdCPU)
endif()
if(ENGINE_WITH_OPENSUBDIV AND OPENSUBDIV_INCLUDE_DIR AND OPENSUBDIV_CPU_LIBRARY)
  add_library(subdivision STATIC src/subdivision.cpp src/far_refinement.cpp)
  target_include_directories(subdivision SYSTEM PRIVATE ${OPENSUBDIV_INCLUDE_DIR})
  target_link_libraries(subdivision PRIVATE ${OPENSUBDIV_CPU_LIBRARY})
  # The variant without OpenSubdiv is compiled with it (never linked), so that it cannot fall
  # behind the header unnoticed.
  add_library(subdivision_without_opensubdiv OBJECT src/subdivision_unavailable.cpp)
  target_include_directories(subdivision_without_opensubdiv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(subdivision_without_opensubdiv PRIVATE engine::core)
  add_dependencies(subdivision subdivision_without_opensubdiv)
else()
  message(STATUS "subdivision library: OpenSubdiv (libosd-dev) not found, built without it (\"subdivision\" keys are errors)")
  add_library(subdivision STATIC src/subdivision.cpp src/subdivision_unavailable.cpp)
endif()
target_include_directories(subdivision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(subdivision PUBLIC engine::core)
