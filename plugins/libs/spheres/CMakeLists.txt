# sphere_set: many spheres of one radius as one Shape (ray-traced, and octahedra for the
# viewer), shared by the mesh plugin's point clouds and the physics plugin's particles.
add_library(sphere_set STATIC src/sphere_set.cpp)
target_include_directories(sphere_set PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sphere_set PUBLIC engine::core)
