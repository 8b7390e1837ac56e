# The OpenGL backend: draws an EvaluatedScene with OpenGL 3.3 core, in a GLFW window or
# headless through OSMesa. Kept out of engine_core, which has no OpenGL in it.
add_library(engine_gl STATIC
  src/gl.cpp
  src/offscreen_context.cpp
  src/shader.cpp
  src/scene_renderer.cpp
  src/color_pass.cpp
  src/environment_map.cpp
  src/gpu_mesh.cpp
  src/lines_pass.cpp
  src/mask_pass.cpp
  src/mesh_cache.cpp
  src/program_cache.cpp
  src/raycast_shapes.cpp
  src/render_target.cpp
  src/shadow_pass.cpp
  src/texture_cache.cpp
  src/overlay.cpp)
target_include_directories(engine_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engine_gl PUBLIC engine::core glad PRIVATE PkgConfig::OSMesa)
target_compile_definitions(engine_gl PRIVATE ENGINE_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")

# build/shaders: the folder beside build/bin where the viewer looks for its shaders.
file(GLOB ENGINE_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(ENGINE_SHADER_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/shaders CACHE INTERNAL "")
set(copied_shaders)
foreach(shader ${ENGINE_SHADER_FILES})
  get_filename_component(name ${shader} NAME)
  add_custom_command(OUTPUT ${ENGINE_SHADER_OUTPUT_DIRECTORY}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${shader} ${ENGINE_SHADER_OUTPUT_DIRECTORY}/${name}
    DEPENDS ${shader})
  list(APPEND copied_shaders ${ENGINE_SHADER_OUTPUT_DIRECTORY}/${name})
endforeach()
add_custom_target(engine_shaders DEPENDS ${copied_shaders})
add_dependencies(engine_gl engine_shaders)
