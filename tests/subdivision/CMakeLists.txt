# Tests of the subdivision library (docs/subdivision.md) against closed forms of Catmull-Clark
# surfaces, and of the "subdivision" key of the mesh and character geometries through their
# plugins loaded from the build tree.
if(TARGET mesh AND TARGET character)
  engine_add_test(subdivision_tests
    SOURCES subdivision_test.cpp subdivision_geometry_test.cpp
    LIBRARIES subdivision engine::core
    DEFINITIONS
      MESH_PLUGIN="$<TARGET_FILE:mesh>"
      CHARACTER_PLUGIN="$<TARGET_FILE:character>"
      ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEPENDS mesh character
    LABELS subdivision)
endif()

# scenes/subdivision.json in both backends (OpenGL through OSMesa, tests/viewer's support).
if(ENGINE_SCENE_PLUGINS_BUILT AND TARGET mesh AND TARGET character)
  engine_add_test(subdivision_scene_tests
    SOURCES subdivision_scene_test.cpp
    LIBRARIES gl_test_support engine_test_support subdivision
    DEFINITIONS ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEPENDS engine_plugins
    LABELS opengl
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${ENGINE_TEST_LSAN_SUPPRESSIONS}")
endif()

# evaluate() allocates nothing: a binary of its own, since tests/allocation's counter replaces
# the global operator new.
engine_add_test(subdivision_allocation_tests
  SOURCES subdivision_allocation_test.cpp ${PROJECT_SOURCE_DIR}/tests/allocation/counting_allocator.cpp
  LIBRARIES subdivision engine::core
  INCLUDES ${PROJECT_SOURCE_DIR}/tests/allocation
  LABELS subdivision)
