# The terrain plugin (docs/terrain.md). The generator and geometry code is a static library
# of its own so that terrain-gen, the tests and the benchmark use exactly the plugin's code.
add_library(terrain_core STATIC
  random.cpp heightfield.cpp terrain_params.cpp surface.cpp lod.cpp heightfield_shape.cpp planet.cpp altitude_material.cpp)
target_include_directories(terrain_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(terrain_core PUBLIC engine::core TBB::tbb)
# Heights must be bit-identical on every machine: no fused multiply-adds (see random.h).
target_compile_options(terrain_core PUBLIC -ffp-contract=off)

engine_add_plugin(terrain SOURCES terrain.cpp LIBRARIES terrain_core)
