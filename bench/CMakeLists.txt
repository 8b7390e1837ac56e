# Benchmarks print their figures; see docs/benchmarks.md.
add_executable(ray_bench ray_bench.cpp)
target_link_libraries(ray_bench PRIVATE engine::core embree TBB::tbb)

# Embree refit against full rebuild for a deforming mesh of a million triangles.
add_executable(deform_bench deform_bench.cpp)
target_link_libraries(deform_bench PRIVATE engine::core TBB::tbb)

if(TARGET terrain)
  add_executable(terrain_bench terrain_bench.cpp)
  target_link_libraries(terrain_bench PRIVATE terrain_generator engine::core)
  add_dependencies(terrain_bench engine_plugins)
endif()

add_executable(shading_bench shading_bench.cpp)
target_link_libraries(shading_bench PRIVATE engine::core benchmark::benchmark)

add_executable(viewer_bench viewer_bench.cpp)
# viewer_support for the viewer's navigation quality (--frame-time).
target_link_libraries(viewer_bench PRIVATE engine_gl engine::core viewer_support)

# CSG rays per second against Embree's built-in spheres (see docs/csg.md).
if(TARGET csg_core)
  add_executable(csg_bench csg_bench.cpp)
  target_link_libraries(csg_bench PRIVATE csg_core engine::core embree TBB::tbb)
  target_compile_definitions(csg_bench PRIVATE ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(csg_bench engine_plugins)
endif()

# Fractal image compression against baseline JPEG at the same file size (see docs/fic.md).
if(TARGET fic)
  add_executable(fic_bench fic_bench.cpp)
  target_link_libraries(fic_bench PRIVATE fic engine::core OpenImageIO::OpenImageIO)
  target_compile_definitions(fic_bench PRIVATE FIC_TEST_IMAGES="${FIC_TEST_IMAGES}")
endif()

# Linear blend skinning against a plain scalar loop (see docs/characters.md).
if(TARGET character_core)
  add_executable(skinning_bench skinning_bench.cpp)
  target_link_libraries(skinning_bench PRIVATE character_core engine::core benchmark::benchmark)
endif()

# The accel plugin's kd-tree against Embree on the same scenes (see docs/acceleration.md).
if(TARGET accel AND TARGET terrain AND TARGET csg AND TARGET shapes)
  add_executable(accel_bench accel_bench.cpp)
  target_link_libraries(accel_bench PRIVATE engine::core benchmark::benchmark)
  target_compile_definitions(accel_bench PRIVATE ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}")
  add_dependencies(accel_bench engine_plugins)
endif()

# Cloth: simulated seconds per wall second (see docs/physics.md).
if(TARGET physics_core)
  add_executable(cloth_bench cloth_bench.cpp)
  target_link_libraries(cloth_bench PRIVATE physics_core engine::core benchmark::benchmark)
endif()
