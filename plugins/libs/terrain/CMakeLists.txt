# terrain_generator: the terrain plugin's random midpoint displacement and noise generators
# and the reading of their scene keys (include <terrain/heightfield.h>, ...; docs/terrain.md),
# shared by the plugin and terrain-gen so that both make the same heights and check the keys
# the same way. The target is not called `terrain`: that is the plugin's.
add_library(terrain_generator STATIC src/random.cpp src/heightfield.cpp src/terrain_params.cpp)
target_include_directories(terrain_generator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(terrain_generator PUBLIC engine::core PRIVATE TBB::tbb)
# Heights must be bit-identical on every machine: no fused multiply-adds (see random.h), here
# and in whatever inlines the generator's headers.
target_compile_options(terrain_generator PUBLIC -ffp-contract=off)
