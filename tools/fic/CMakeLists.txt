# fic: encode images to .fic files, decode them at any size, print what a file holds
# (docs/fic.md).
if(NOT TARGET fic)
  return()
endif()
add_executable(fic-tool main.cpp)
set_target_properties(fic-tool PROPERTIES OUTPUT_NAME fic)
target_link_libraries(fic-tool PRIVATE fic engine::core tool_command_line)
