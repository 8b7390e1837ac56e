# brep: the boundary representation, its validity checks, mesh exports and render mesh
# (include <solid/brep.h>, <solid/render_mesh.h>). Renderer-free: it links the engine core for
# engine::Error and the mesh type, and CGAL for exact predicates and triangulation.
find_package(CGAL 5.5 QUIET)
if(NOT CGAL_FOUND)
  message(STATUS "brep library: CGAL 5.5 not found, left out (the solid plugin and the csg plugin's B-rep need it)")
  return()
endif()
add_library(brep STATIC
  src/brep.cpp src/brep_merge.cpp src/brep_triangulate.cpp src/brep_check.cpp src/brep_io.cpp src/brep_render.cpp)
target_include_directories(brep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brep PUBLIC engine::core glm::glm PRIVATE CGAL::CGAL)
