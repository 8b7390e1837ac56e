# Solid modelling beside CSG (docs/solid-modelling.md).
# brep: the boundary representation, its validity checks and mesh exports. Renderer-free: it
# links the engine core only for engine::Error, and CGAL for exact predicates and
# triangulation.
add_library(brep STATIC
  src/brep.cpp src/brep_merge.cpp src/brep_triangulate.cpp src/brep_check.cpp src/brep_io.cpp)
target_include_directories(brep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brep PUBLIC engine::core glm::glm PRIVATE CGAL::CGAL)
