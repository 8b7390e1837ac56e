# The csg plugin as a build without the B-rep libraries makes it: brepShape() from
# brep_shape_unavailable.cpp, tested here in every build, since a default build links the
# plugin with the real one.
if(TARGET csg_core)
  engine_add_test(csg_plugin_tests
    SOURCES no_brep_test.cpp ${PROJECT_SOURCE_DIR}/plugins/csg/src/brep_shape_unavailable.cpp
    LIBRARIES csg_core engine::core
    INCLUDES ${PROJECT_SOURCE_DIR}/plugins/csg/src
    LABELS csg)
endif()
