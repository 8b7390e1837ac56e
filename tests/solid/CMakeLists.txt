# Tests of solid modelling (docs/solid-modelling.md): the B-rep and its validity checks, level
# sets, CSG to B-rep, the hybrid solid, and csg-info's B-rep report; with the plugins that
# render B-reps, those of them that are built.
if(NOT TARGET csg_brep)
  return()  # no CGAL or OpenVDB: none of the solid-modelling libraries
endif()
file(GLOB SOLID_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT (TARGET csg AND TARGET shapes))
  list(REMOVE_ITEM SOLID_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/csg_info_test.cpp
                                      ${CMAKE_CURRENT_SOURCE_DIR}/csg_representation_test.cpp)
endif()
if(NOT (TARGET solid AND TARGET csg))
  list(REMOVE_ITEM SOLID_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/vdb_solid_test.cpp)
endif()
# Rendering tests load every plugin of the build.
engine_add_test(solid_tests
  SOURCES ${SOLID_TEST_SOURCES}
  LIBRARIES brep levelset csg_brep engine::core engine_test_support nlohmann_json::nlohmann_json
  DEFINITIONS
    SOLID_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/solid"
    ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CSG_INFO_BINARY="$<TARGET_FILE:csg-info>"
  DEPENDS csg-info engine_plugins
  LABELS solid
  SHARDS 2
  ENVIRONMENT "ENGINE_PLUGIN_PATH=${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")
