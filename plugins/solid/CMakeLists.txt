# Solid modelling beside CSG (docs/solid-modelling.md).
# brep: the boundary representation, its validity checks and mesh exports. Renderer-free: it
# links the engine core only for engine::Error, and CGAL for exact predicates and
# triangulation.
add_library(brep STATIC
  src/brep.cpp src/brep_merge.cpp src/brep_triangulate.cpp src/brep_check.cpp src/brep_io.cpp src/brep_render.cpp)
target_include_directories(brep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brep PUBLIC engine::core glm::glm PRIVATE CGAL::CGAL)

# solid_vdb: spatial enumeration as OpenVDB level sets (narrow-band sampling, meshing,
# booleans, .vdb files). A library of its own so that brep stays free of OpenVDB.
add_library(solid_vdb STATIC src/level_set.cpp)
target_include_directories(solid_vdb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(solid_vdb PUBLIC engine::core glm::glm PRIVATE OpenVDB::openvdb)
# OpenVDB's templates (grid registration, type names) must see the library's own symbols: with
# the project's hidden default visibility openvdb::initialize() crashes.
set_target_properties(solid_vdb PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF)

# solid_csg: CSG trees to B-reps (exact by CGAL corefinement, or through a level set) and the
# hybrid solid. Only when the CSG plugin's library is there.
if(TARGET csg_core)
  add_library(solid_csg STATIC src/csg_brep.cpp src/csg_exact.cpp)
  target_include_directories(solid_csg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(solid_csg PUBLIC brep solid_vdb csg_core PRIVATE CGAL::CGAL)
  # GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's corefinement (a boost::optional
  # in self_intersections.h) once it is inlined here.
  set_source_files_properties(src/csg_exact.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

# csg-info (plugins/csg) reports each solid's B-rep and exports it, and the csg plugin renders
# it in place of the tree ("representation": "brep"). No cycle: solid_csg links csg_core, the
# library, not the plugin.
if(TARGET csg-info)
  target_link_libraries(csg-info PRIVATE solid_csg)
endif()
if(TARGET csg)
  target_link_libraries(csg PRIVATE solid_csg)
endif()

# The solid plugin: "solid.vdb", a level set read back as a solid and rendered as its B-rep.
engine_add_plugin(solid SOURCES src/plugin.cpp LIBRARIES brep solid_vdb)
