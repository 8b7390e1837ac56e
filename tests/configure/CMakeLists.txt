# Configure-only checks that the plugins stand alone (docs/plugins.md, "Build options"):
# each plugin folder left out in turn still configures, with the others built; the csg
# plugin configures without CGAL and OpenVDB; and the configure refuses a plugin that links
# another plugin's code. Configuring takes seconds; building every variant would not.
# The script's -D arguments must come before -P.
set(configure_check ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DGENERATOR=${CMAKE_GENERATOR})
set(check_script -P ${CMAKE_CURRENT_SOURCE_DIR}/configure_check.cmake)
set(quick_options "-DENGINE_BUILD_TESTS=OFF|-DENGINE_BUILD_BENCHMARKS=OFF|-DCMAKE_BUILD_TYPE=Release")
set(output_root ${CMAKE_BINARY_DIR}/test-output/configure)

file(GLOB plugin_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/plugins/*)
set(plugin_names)
foreach(dir ${plugin_dirs})
  get_filename_component(name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT name STREQUAL "libs")
    list(APPEND plugin_names ${name})
  endif()
endforeach()

foreach(name ${plugin_names})
  string(MAKE_C_IDENTIFIER ${name} option_name)
  string(TOUPPER ${option_name} option_name)
  # The others, in the order plugins/CMakeLists.txt reports them.
  set(others ${plugin_names})
  list(REMOVE_ITEM others ${name})
  list(JOIN others " " others)
  add_test(NAME configure_without_${name}
           COMMAND ${configure_check} -DBINARY=${output_root}/without-${name}
                   "-DOPTIONS=${quick_options}|-DENGINE_WITH_${option_name}=OFF"
                   "-DEXPECT_OUTPUT=Plugins built: ${others}; left out: ${name}" ${check_script})
  set_tests_properties(configure_without_${name} PROPERTIES LABELS configure)
endforeach()

# No CGAL, no OpenVDB (CMAKE_DISABLE_FIND_PACKAGE_<name> makes find_package fail as on a
# machine without them): the csg plugin builds without its B-rep; the solid plugin, which
# cannot, stops the configure with a message that says how to leave it out. The other plugins
# built are not listed, so that adding a plugin does not change the expectation.
set(no_solid_packages "-DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON|-DCMAKE_DISABLE_FIND_PACKAGE_OpenVDB=ON")
add_test(NAME configure_csg_without_cgal_openvdb
         COMMAND ${configure_check} -DBINARY=${output_root}/csg-without-cgal-openvdb
                 "-DOPTIONS=${quick_options}|${no_solid_packages}|-DENGINE_WITH_SOLID=OFF"
                 "-DEXPECT_OUTPUT=csg plugin: without B-rep support.*Plugins built: ([^;]* )?csg mesh( [^;]*)?; left out: solid" ${check_script})
add_test(NAME configure_solid_needs_cgal_openvdb
         COMMAND ${configure_check} -DBINARY=${output_root}/solid-without-cgal-openvdb
                 "-DOPTIONS=${quick_options}|${no_solid_packages}" -DEXPECT_FAILURE=ON
                 "-DEXPECT_OUTPUT=solid plugin needs the brep and levelset libraries.*-DENGINE_WITH_SOLID=OFF" ${check_script})

# No OpenSubdiv: the subdivision library is built without it, and the mesh and character
# plugins that link it are still built.
add_test(NAME configure_without_opensubdiv
         COMMAND ${configure_check} -DBINARY=${output_root}/without-opensubdiv
                 "-DOPTIONS=${quick_options}|-DENGINE_WITH_OPENSUBDIV=OFF"
                 "-DEXPECT_OUTPUT=subdivision library: OpenSubdiv \\(libosd-dev\\) not found, built without it.*Plugins built: ([^;]* )?character( [^;]*)? mesh( [^;]*)?;"
                 ${check_script})
set_tests_properties(configure_without_opensubdiv PROPERTIES LABELS configure)

# cross-plugin/: plugin b links a library from plugin a's folder, which the check refuses.
add_test(NAME configure_refuses_cross_plugin_link
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/cross-plugin -DGENERATOR=${CMAKE_GENERATOR}
                 -DBINARY=${output_root}/cross-plugin -DEXPECT_FAILURE=ON
                 "-DOPTIONS=-DENGINE_PROJECT_CMAKE_DIR=${PROJECT_SOURCE_DIR}/cmake"
                 "-DEXPECT_OUTPUT=links a_core, which is defined in the plugin folder .*/plugins/a"
                 ${check_script})
set_tests_properties(configure_csg_without_cgal_openvdb configure_solid_needs_cgal_openvdb
                     configure_refuses_cross_plugin_link PROPERTIES LABELS configure)
