# The option parser and the interactive camera are a library of their own (no GLFW) so that
# the tests can exercise them.
add_library(viewer_support STATIC options.cpp camera_controller.cpp)
target_include_directories(viewer_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viewer_support PUBLIC render_options engine::core)

add_executable(viewer main.cpp window_app.cpp progressive.cpp)
target_link_libraries(viewer PRIVATE viewer_support engine_gl engine::core glfw Threads::Threads)
