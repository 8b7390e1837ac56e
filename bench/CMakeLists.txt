# Benchmarks print their figures; see docs/benchmarks.md.
add_executable(ray_bench ray_bench.cpp)
target_link_libraries(ray_bench PRIVATE engine::core embree TBB::tbb)

# Embree refit against full rebuild for a deforming mesh of a million triangles.
add_executable(deform_bench deform_bench.cpp)
target_link_libraries(deform_bench PRIVATE engine::core TBB::tbb)

if(TARGET terrain)
  add_executable(terrain_bench terrain_bench.cpp)
  target_link_libraries(terrain_bench PRIVATE terrain_generator engine::core)
  target_compile_definitions(terrain_bench PRIVATE ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(terrain_bench engine_plugins)
endif()

add_executable(shading_bench shading_bench.cpp)
target_link_libraries(shading_bench PRIVATE engine::core benchmark::benchmark)

add_executable(viewer_bench viewer_bench.cpp)
# viewer_support for the viewer's navigation quality (--frame-time).
target_link_libraries(viewer_bench PRIVATE engine_gl engine::core viewer_support)
target_compile_definitions(viewer_bench PRIVATE ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # --foxes: the Fox test data

# CSG rays per second against Embree tracing the same shapes natively, and the scaling cases
# against POV-Ray (see docs/csg.md).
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

# Skinning against a plain scalar loop, sampling, and refit against rebuild of a skinned mesh (see docs/characters.md).
if(TARGET character_core)
  add_executable(skinning_bench skinning_bench.cpp)
  target_link_libraries(skinning_bench PRIVATE character_core engine::core benchmark::benchmark)
  # The Fox evaluated through the plugin, refitted and rebuilt in Embree.
  target_compile_definitions(skinning_bench PRIVATE CHARACTER_PLUGIN="$<TARGET_FILE:character>"
                                                    CHARACTER_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/character/data")
  add_dependencies(skinning_bench character)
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
  # Boids: one step's time per boid (see docs/physics.md).
  add_executable(flock_bench flock_bench.cpp)
  target_link_libraries(flock_bench PRIVATE physics_core engine::core benchmark::benchmark)
  # Particles: one step's time per particle, colliding with a CSG solid (see docs/physics.md).
  add_executable(particle_bench particle_bench.cpp)
  target_link_libraries(particle_bench PRIVATE physics_core csg_core engine::core benchmark::benchmark)
endif()

# Inside/outside a closed mesh: the spatial library's octree against ray parity (docs/acceleration.md).
if(TARGET spatial)
  add_executable(spatial_bench spatial_bench.cpp)
  target_link_libraries(spatial_bench PRIVATE spatial engine::core)
  # The test meshes (tests/spatial/closed_meshes.h, on tests/solid/test_shapes.h): a torus and its exact shape.
  target_include_directories(spatial_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/spatial ${PROJECT_SOURCE_DIR}/tests/solid)
endif()

# Catmull-Clark per-frame evaluation of a refined cage (see docs/subdivision.md).
add_executable(subdivision_bench subdivision_bench.cpp)
target_link_libraries(subdivision_bench PRIVATE subdivision engine::core)

# Each benchmark run once at a tiny size by the test suite (label bench), so that none stops
# building or running unnoticed; the figures of such a run mean nothing and nothing asserts
# them (docs/benchmarks.md has the real runs).
if(ENGINE_BUILD_TESTS)
  set(bench_smoke_runs
    "ray_bench --grid 16 --width 32 --height 24 --repeats 1"
    "deform_bench --grid 16 --frames 2 --rays 1000"
    "shading_bench --benchmark_min_time=0.01"
    "viewer_bench --width 32 --height 24 --frames 2 --grid 16 --samples 1"
    "terrain_bench --repeats 1 --no-numpy"
    "csg_bench --width 32 --height 24 --repeats 1 --no-povray"
    "fic_bench --ratios 16 --repeats 1"
    "skinning_bench --benchmark_filter=/100000$|/60$|foxFrames --benchmark_min_time=0.01"
    "accel_bench --benchmark_filter=Build/csg --benchmark_min_time=0.01"
    "cloth_bench --benchmark_filter=Cloth/64"
    "flock_bench --benchmark_filter=Flock/1000/"
    "particle_bench --benchmark_filter=Particles/10000/"
    "spatial_bench --rings 32 --segments 16 --points 1000 --parity-points 100"
    "subdivision_bench --rings 8 --segments 6 --frames 2 --surface limit")
  foreach(run ${bench_smoke_runs})
    separate_arguments(arguments UNIX_COMMAND "${run}")
    list(POP_FRONT arguments bench)
    if(TARGET ${bench})
      add_test(NAME bench/${bench} COMMAND ${bench} ${arguments})
      set_tests_properties(bench/${bench} PROPERTIES LABELS bench)
    endif()
  endforeach()
endif()
