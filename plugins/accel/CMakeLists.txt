# The accel plugin (docs/acceleration.md): the kd-tree and octree accelerators. Its spatial structures are
# a static library of their own, so that the tests and the benchmark use the plugin's code.
add_library(accel_core STATIC kdtree.cpp octree.cpp)
target_include_directories(accel_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(accel_core PUBLIC engine::core)

engine_add_plugin(accel SOURCES accel.cpp LIBRARIES accel_core)
