# engine_add_plugin(<name> SOURCES <files...> [LIBRARIES <libs...>])
#
# Builds plugins/<name>/ as a shared library `<name>.so` (no "lib" prefix) into
# build/plugins/, where `render` and `viewer` look by default. A plugin links only
# against the engine's public interface (engine::core).
function(engine_add_plugin name)
  cmake_parse_arguments(PLUGIN "" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT PLUGIN_OUTPUT_DIRECTORY)
    set(PLUGIN_OUTPUT_DIRECTORY ${ENGINE_PLUGIN_OUTPUT_DIRECTORY})
  endif()
  add_library(${name} MODULE ${PLUGIN_SOURCES})
  target_link_libraries(${name} PRIVATE engine::core ${PLUGIN_LIBRARIES})
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${PLUGIN_OUTPUT_DIRECTORY})
  # Unresolved symbols must fail at link time, not when the host dlopens the plugin.
  target_link_options(${name} PRIVATE -Wl,--no-undefined)
  set_property(GLOBAL APPEND PROPERTY ENGINE_PLUGINS ${name})
endfunction()
