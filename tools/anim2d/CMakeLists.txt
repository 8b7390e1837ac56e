# anim2d: sprite animations and Beier–Neely morphs to numbered image sequences
# (docs/2d-animation.md).
add_executable(anim2d-tool main.cpp)
set_target_properties(anim2d-tool PROPERTIES OUTPUT_NAME anim2d)
target_link_libraries(anim2d-tool PRIVATE anim2d engine::core tool_command_line)
