# csg_brep: CSG trees to B-reps (exact by CGAL corefinement, or through a level set), the
# hybrid solid, and the B-rep options of a "csg" geometry's keys (include <solid/csg_brep.h>,
# <solid/csg_brep_options.h>). Only when the three libraries it joins are there.
if(NOT (TARGET csg_core AND TARGET brep AND TARGET levelset))
  message(STATUS "csg_brep library: needs csg_core, brep (CGAL) and levelset (OpenVDB), left out")
  return()
endif()
find_package(CGAL 5.5 QUIET)  # found by brep already; its targets are directory-scoped
add_library(csg_brep STATIC src/csg_brep.cpp src/csg_exact.cpp)
target_include_directories(csg_brep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(csg_brep PUBLIC csg_core brep levelset PRIVATE CGAL::CGAL)
# GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's corefinement (a boost::optional
# in self_intersections.h) once it is inlined here.
set_source_files_properties(src/csg_exact.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
