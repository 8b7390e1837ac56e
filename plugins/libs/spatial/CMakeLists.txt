# spatial: queries over points and boxes (docs/acceleration.md, "Query library"): an octree
# with point location, radius, k-nearest, box and frustum queries, for any plugin that asks "what is
# near here" (include <spatial/octree.h>).
add_library(spatial STATIC src/octree.cpp src/closed_mesh_octree.cpp src/polygon_bsp.cpp)
target_include_directories(spatial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spatial PUBLIC engine::core)
