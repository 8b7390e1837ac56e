# The terrain plugin (docs/terrain.md) on the generator library (plugins/libs/terrain, which
# terrain-gen shares). Its geometry and material code is a static library of its own so that
# the tests and the benchmark use exactly the plugin's code.
add_library(terrain_core STATIC surface.cpp lod.cpp heightfield_shape.cpp planet.cpp altitude_material.cpp)
target_include_directories(terrain_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(terrain_core PUBLIC terrain_generator engine::core TBB::tbb)

engine_add_plugin(terrain SOURCES terrain.cpp LIBRARIES terrain_core)

# The viewer's GLSL for terrain.altitude (shaders/terrain_altitude.glsl) is compiled into the
# plugin as MaterialPreview::shader: a plugin cannot rely on finding the shader folder.
set(TERRAIN_ALTITUDE_GLSL ${PROJECT_SOURCE_DIR}/shaders/terrain_altitude.glsl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TERRAIN_ALTITUDE_GLSL})
file(READ ${TERRAIN_ALTITUDE_GLSL} TERRAIN_ALTITUDE_GLSL_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/terrain_altitude_glsl.h
     CONTENT "#pragma once\n// Generated from shaders/terrain_altitude.glsl by plugins/terrain/CMakeLists.txt.\nnamespace terrain {\ninline constexpr const char* kAltitudeGlsl = R\"glsl(${TERRAIN_ALTITUDE_GLSL_TEXT})glsl\";\n}\n"
     @ONLY)
target_include_directories(terrain_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
