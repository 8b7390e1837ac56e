# Tests of the character plugin (docs/characters.md): the animation jobs and the glTF import
# against the plugin's own code (character_core), and the "character" geometry through the
# plugin loaded from the build tree, on the small glTF files in data/ (each with its SOURCE.txt),
# and scenes/cesium-man.json (which also uses the shapes plugin's quad); foot planting uses the
# terrain plugin's terrain.fractal as its ground.
if(TARGET character AND TARGET shapes AND TARGET terrain)
  engine_add_test(character_tests
    SOURCES gltf_reference_test.cpp animation_jobs_test.cpp character_geometry_test.cpp bvh_import_test.cpp ik_jobs_test.cpp foot_planting_test.cpp fox_scene_test.cpp
    LIBRARIES character_core engine::core engine_test_support nlohmann_json::nlohmann_json
    DEFINITIONS
      CHARACTER_PLUGIN="$<TARGET_FILE:character>"
      SHAPES_PLUGIN="$<TARGET_FILE:shapes>"
      TERRAIN_PLUGIN="$<TARGET_FILE:terrain>"
      ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CHARACTER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    DEPENDS character shapes terrain
    LABELS character)
endif()
