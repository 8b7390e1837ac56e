# spatial (docs/acceleration.md, "Query library"): an octree and a quadtree with point location,
# radius, k-nearest, box and frustum queries for any plugin that asks "what is near here"
# (<spatial/region_tree.h>); inside/outside a closed mesh (<spatial/closed_mesh_octree.h>); polygons
# back to front (<spatial/polygon_bsp.h>).
add_library(spatial STATIC src/region_tree.cpp src/closed_mesh_octree.cpp src/polygon_bsp.cpp)
target_include_directories(spatial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spatial PUBLIC engine::core)
