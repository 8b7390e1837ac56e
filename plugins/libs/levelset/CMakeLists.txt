# levelset: spatial enumeration as OpenVDB level sets (narrow-band sampling, meshing,
# booleans, .vdb files) and the double-precision triangle mesh they exchange (include
# <solid/level_set.h>, <solid/mesh.h>). A library of its own so that brep stays free of OpenVDB.
find_package(OpenVDB QUIET)  # cmake/FindOpenVDB.cmake
if(NOT OpenVDB_FOUND)
  message(STATUS "levelset library: OpenVDB not found, left out (the solid plugin and the csg plugin's B-rep need it)")
  return()
endif()
add_library(levelset STATIC src/level_set.cpp)
target_include_directories(levelset PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levelset PUBLIC engine::core glm::glm PRIVATE OpenVDB::openvdb)
# OpenVDB's templates (grid registration, type names) must see the library's own symbols: with
# the project's hidden default visibility openvdb::initialize() crashes.
set_target_properties(levelset PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF)
