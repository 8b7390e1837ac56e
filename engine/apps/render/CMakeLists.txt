add_executable(render main.cpp)
target_link_libraries(render PRIVATE engine::core TBB::tbb)
