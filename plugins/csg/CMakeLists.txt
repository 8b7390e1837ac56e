# csg_core: the CSG tree, its ray and point queries, mass properties and tessellation, as a
# static library that the plugin, csg-info, the tests and the benchmark link (and other
# modellers may: include <csg/solid.h>).
add_library(csg_core STATIC
  src/solid.cpp src/primitives.cpp src/polynomial.cpp src/parse.cpp src/mass.cpp src/tessellate.cpp
  src/csg_shape.cpp src/scene_solids.cpp)
target_include_directories(csg_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(csg_core PUBLIC engine::core)

engine_add_plugin(csg SOURCES src/plugin.cpp LIBRARIES csg_core)

# csg-info SCENE: mass properties of every CSG solid of a scene, as JSON.
add_executable(csg-info src/csg_info.cpp)
target_link_libraries(csg-info PRIVATE csg_core engine::core)
target_link_libraries(csg-info PRIVATE nlohmann_json::nlohmann_json)
# Scenes may hold other geometry types too: build the plugins it loads.
add_dependencies(csg-info engine_plugins)
