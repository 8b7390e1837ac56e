# The option parser is a library of its own so that the tests can exercise every flag.
add_library(render_options STATIC options.cpp)
target_include_directories(render_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(render_options PUBLIC engine::core)

add_executable(render main.cpp)
target_link_libraries(render PRIVATE render_options engine::core)
