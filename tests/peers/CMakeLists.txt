# The engine against independent renderers: committed data passes of POV-Ray 3.7 (masks and
# distances of CSG and height-field scenes) and a converged Mitsuba 3 image of a path-traced
# scene, made by tests/peers/make-references, so that the suite runs without either peer.
if(ENGINE_SCENE_PLUGINS_BUILT)
  engine_add_test(peer_tests
    SOURCES povray_test.cpp mitsuba_test.cpp
    LIBRARIES engine::core engine_test_support
    DEFINITIONS ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEPENDS engine_plugins
    LABELS peers)
endif()
