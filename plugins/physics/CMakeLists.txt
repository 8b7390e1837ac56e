# The physics plugin (docs/physics.md): simulated geometry on the engine's simulation contract.
# The physics is a static library of its own so that the tests and the benchmark run exactly
# the plugin's code; the plugin itself only reads scene keys. CSG colliders use the csg
# library (plugins/libs/csg), never the csg plugin; particles are drawn with the sphere_set
# library (plugins/libs/spheres); terrain colliders the terrain library's height fields
# (plugins/libs/terrain), closed-mesh colliders the spatial library's octrees (plugins/libs/spatial).
add_library(physics_core STATIC mass_spring.cpp implicit_euler.cpp colliders.cpp surface_colliders.cpp self_collision.cpp cloth_sheet.cpp cloth.cpp particles.cpp flock.cpp air_flow.cpp emitter_shapes.cpp)
target_include_directories(physics_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(physics_core PUBLIC engine::core spatial terrain_generator PRIVATE csg_core sphere_set)

engine_add_plugin(physics SOURCES physics.cpp LIBRARIES physics_core csg_core sphere_set terrain_generator)
