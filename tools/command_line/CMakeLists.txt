# What the command-line tools share (exit statuses, usage errors, option values): header only.
add_library(tool_command_line INTERFACE)
target_include_directories(tool_command_line INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tool_command_line INTERFACE engine::core)
