# Tests of the physics plugin (docs/physics.md): the integrators against closed forms and
# energy theory, the cloth's strain limiting, collisions and determinism on the plugin's own
# code (physics_core), its scene-file errors through build/plugins/physics.so as the
# applications load it, and baking.
if(TARGET physics)
  engine_add_test(physics_tests
    SOURCES mass_spring_test.cpp implicit_euler_test.cpp cloth_test.cpp cloth_mesh_test.cpp cloth_air_test.cpp cloth_surface_collision_test.cpp cloth_self_collision_test.cpp particles_test.cpp flock_test.cpp physics_plugin_test.cpp
            air_flow_test.cpp particle_emitters_test.cpp particle_render_test.cpp
    LIBRARIES physics_core csg_core sphere_set engine::core engine_test_support
    INCLUDES ${PROJECT_SOURCE_DIR}/tests/unit ${PROJECT_SOURCE_DIR}/tests/support
    DEFINITIONS
      ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}"
    DEPENDS engine_plugins
    LABELS physics)
endif()
