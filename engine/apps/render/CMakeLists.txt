# The option parser, tiles and checkpoints are a library of their own so that the tests can
# exercise every flag and file.
add_library(render_options STATIC options.cpp tiles.cpp checkpoint.cpp)
target_include_directories(render_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(render_options PUBLIC engine::core)
target_compile_definitions(render_options PRIVATE ENGINE_VERSION="${PROJECT_VERSION}")

add_executable(render main.cpp)
target_link_libraries(render PRIVATE render_options engine::core)
