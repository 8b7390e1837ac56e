# The libraries plugins and tools share (plugins/libs) come first, so that each plugin can
# test for the ones it uses.
add_subdirectory(libs)

# Every other folder here with a CMakeLists.txt is a plugin (see docs/plugins.md), built unless
# configured with -DENGINE_WITH_<NAME>=OFF (NAME: the folder's name in capitals).
file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(built_plugins)
set(left_out_plugins)
foreach(dir ${plugin_dirs})
  get_filename_component(name ${dir} NAME)
  if(name STREQUAL "libs" OR NOT IS_DIRECTORY ${dir} OR NOT EXISTS ${dir}/CMakeLists.txt)
    continue()
  endif()
  set_property(GLOBAL APPEND PROPERTY ENGINE_PLUGIN_FOLDERS ${dir})
  string(MAKE_C_IDENTIFIER ${name} option_name)
  string(TOUPPER ${option_name} option_name)
  option(ENGINE_WITH_${option_name} "Build the ${name} plugin (plugins/${name})" ON)
  if(ENGINE_WITH_${option_name})
    add_subdirectory(${dir})
    list(APPEND built_plugins ${name})
  else()
    list(APPEND left_out_plugins ${name})
  endif()
endforeach()
list(JOIN built_plugins " " built_plugins)
list(JOIN left_out_plugins " " left_out_plugins)
message(STATUS "Plugins built: ${built_plugins}; left out: ${left_out_plugins}")
