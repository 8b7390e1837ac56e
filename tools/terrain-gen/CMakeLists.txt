# terrain-gen: the terrain plugin's generator on the command line (docs/terrain.md).
add_executable(terrain-gen main.cpp)
target_link_libraries(terrain-gen PRIVATE terrain_generator engine::core tool_command_line)
