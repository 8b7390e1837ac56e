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

# engine_check_plugin_isolation(<folder>...)
#
# Fails the configure if code in one plugin's folder is used from outside it. The targets of
# each folder given (and of its subfolders) are checked: a target may link targets defined
# in its own plugin folder, in plugins/libs or outside plugins/, never those of another plugin
# folder, directly or through the targets it links; the include folders it has, or gets from
# what it links, may not lie in another plugin's folder; and its sources may not include
# paths with "..", which would reach past any include folder. Plugin folders are those that
# plugins/CMakeLists.txt found (the global property ENGINE_PLUGIN_FOLDERS), built or not.
function(engine_check_plugin_isolation)
  foreach(folder ${ARGN})
    get_property(targets DIRECTORY ${folder} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(target ${targets})
      _engine_check_target_isolation(${target})
    endforeach()
    get_property(subfolders DIRECTORY ${folder} PROPERTY SUBDIRECTORIES)
    if(subfolders)
      engine_check_plugin_isolation(${subfolders})
    endif()
  endforeach()
endfunction()

# The plugin folder that `path` lies in, or "" if none.
function(_engine_plugin_folder_of path out)
  get_property(plugin_folders GLOBAL PROPERTY ENGINE_PLUGIN_FOLDERS)
  set(result "")
  foreach(folder ${plugin_folders})
    cmake_path(IS_PREFIX folder "${path}" NORMALIZE inside)
    if(inside)
      set(result ${folder})
    endif()
  endforeach()
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

function(_engine_check_target_isolation target)
  get_target_property(own_dir ${target} SOURCE_DIR)
  _engine_plugin_folder_of(${own_dir} own_folder)

  # The target and, breadth first, every project target it links.
  set(queue ${target})
  set(seen)
  while(queue)
    list(POP_FRONT queue current)
    if(current IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${current})
    get_target_property(current_dir ${current} SOURCE_DIR)
    _engine_plugin_folder_of(${current_dir} folder)
    if(folder AND NOT folder STREQUAL own_folder)
      message(FATAL_ERROR "${target} (${own_dir}) links ${current}, which is defined in the plugin folder ${folder}. "
                          "Code that plugins or tools share goes into a library of plugins/libs (docs/plugins.md).")
    endif()
    if(current STREQUAL target)
      set(include_property INCLUDE_DIRECTORIES)
      set(link_properties LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    else()
      set(include_property INTERFACE_INCLUDE_DIRECTORIES)
      set(link_properties INTERFACE_LINK_LIBRARIES)
    endif()
    get_target_property(includes ${current} ${include_property})
    foreach(include ${includes})
      if(include AND NOT include MATCHES "\\$<")
        _engine_plugin_folder_of(${include} folder)
        if(folder AND NOT folder STREQUAL own_folder)
          message(FATAL_ERROR "${target} (${own_dir}) has the include folder ${include}, inside the plugin folder "
                              "${folder}. A plugin includes <engine/...>, its own headers and plugins/libs only (docs/plugins.md).")
        endif()
      endif()
    endforeach()
    foreach(property ${link_properties})
      get_target_property(libraries ${current} ${property})
      foreach(library ${libraries})
        string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" library "${library}")
        if(NOT TARGET ${library})
          continue()  # a file, a flag, or an imported target of another folder
        endif()
        get_target_property(aliased ${library} ALIASED_TARGET)
        if(aliased)
          set(library ${aliased})
        endif()
        get_target_property(imported ${library} IMPORTED)
        if(NOT imported)
          list(APPEND queue ${library})
        endif()
      endforeach()
    endforeach()
  endwhile()

  get_target_property(sources ${target} SOURCES)
  file(GLOB_RECURSE headers ${own_dir}/*.h ${own_dir}/*.hpp)
  foreach(source ${sources} ${headers})
    cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY ${own_dir})
    if(source MATCHES "\\$<" OR NOT EXISTS ${source})
      continue()  # generated
    endif()
    file(STRINGS ${source} escaping REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"][^>\"]*\\.\\.[/\\\\]")
    if(escaping)
      list(GET escaping 0 first)
      message(FATAL_ERROR "${source}: '${first}' reaches outside the include folders with \"..\" (docs/plugins.md).")
    endif()
  endforeach()
endfunction()
