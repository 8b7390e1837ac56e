# The option parser is a library of its own so that the tests can exercise every flag.
add_library(viewer_options STATIC options.cpp)
target_include_directories(viewer_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viewer_options PUBLIC render_options engine::core)

add_executable(viewer main.cpp window_app.cpp camera_controller.cpp progressive.cpp)
target_link_libraries(viewer PRIVATE viewer_options engine_gl engine::core glfw Threads::Threads)
