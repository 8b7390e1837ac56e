# Benchmarks print their figures; see docs/benchmarks.md.
add_executable(ray_bench ray_bench.cpp)
target_link_libraries(ray_bench PRIVATE engine::core embree TBB::tbb)

add_executable(viewer_bench viewer_bench.cpp)
target_link_libraries(viewer_bench PRIVATE engine_gl engine::core)
