# Tests of the character plugin (docs/characters.md): the animation jobs and the glTF import
# against the plugin's own code (character_core), and the "character" geometry through the
# plugin loaded from the build tree, on the small glTF files in data/ (each with its SOURCE.txt),
# and scenes/cesium-man.json (which also uses the shapes plugin's quad). Foot planting and the
# Fox scene need the terrain plugin's terrain.fractal as their ground: without it they are left out.
if(TARGET character AND TARGET shapes)
  set(character_test_sources gltf_reference_test.cpp animation_jobs_test.cpp character_geometry_test.cpp bvh_import_test.cpp ik_jobs_test.cpp
      gltf_texture_test.cpp retarget_test.cpp bvh_writer_test.cpp skinning_jobs_test.cpp layers_test.cpp sampling_accuracy_test.cpp)
  set(character_test_plugins character shapes)
  set(character_test_definitions)
  if(TARGET terrain)
    list(APPEND character_test_sources foot_planting_test.cpp fox_scene_test.cpp)
    list(APPEND character_test_plugins terrain)
    list(APPEND character_test_definitions TERRAIN_PLUGIN="$<TARGET_FILE:terrain>")
  endif()
  engine_add_test(character_tests
    SOURCES ${character_test_sources}
    LIBRARIES character_core engine::core engine_test_support nlohmann_json::nlohmann_json
    DEFINITIONS
      CHARACTER_PLUGIN="$<TARGET_FILE:character>"
      SHAPES_PLUGIN="$<TARGET_FILE:shapes>"
      ${character_test_definitions}
      ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CHARACTER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    DEPENDS ${character_test_plugins}
    LABELS character)
endif()
