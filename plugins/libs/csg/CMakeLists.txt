# csg_core: the CSG tree, its ray and point queries, parsing from a scene's "csg" geometry,
# mass properties, tessellation and the tree as an engine Shape (include <csg/...>). The csg
# plugin, csg-info, the tests and the benchmark link it, and other modellers may. The target
# is not called `csg`: that is the plugin's.
add_library(csg_core STATIC
  src/solid.cpp src/primitives.cpp src/polynomial.cpp src/parse.cpp src/mass.cpp src/tessellate.cpp
  src/csg_shape.cpp src/scene_solids.cpp src/shader_program.cpp)
target_include_directories(csg_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(csg_core PUBLIC engine::core)
