# Fuzz targets (docs/testing.md, "Fuzzing"): one LLVMFuzzerTestOneInput per parser or decoder,
# each with its seed corpus (the project's own test files, globbed where they are, and the
# small files of seeds/<name>), its regression inputs (regressions/<name>: every crash or hang
# a fuzzer found, after its fix) and optionally a dictionary (dictionaries/<name>.dict).
#
# - With ENGINE_FUZZ (clang, tools/fuzz): build/bin/fuzz_<name>, a libFuzzer program, and
#   build/fuzz/<name>.seeds, the list of its seed and regression files, which tools/fuzz reads.
# - Otherwise (the test suite, GCC): build/bin/fuzz_<name>_replay, the same target with
#   replay_main.cpp, and the CTest test fuzz_<name> (label fuzz), which runs every seed and
#   regression input once, in both of CI's passes.

set(ENGINE_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# engine_fuzz_target(<name> SOURCES <files...> LIBRARIES <targets...> [INCLUDES <dirs...>]
#                    SEEDS <globs...>)
function(engine_fuzz_target name)
  cmake_parse_arguments(FUZZ "" "" "SOURCES;LIBRARIES;INCLUDES;SEEDS" ${ARGN})
  set(inputs)
  foreach(pattern ${FUZZ_SEEDS} ${ENGINE_FUZZ_DIR}/seeds/${name}/* ${ENGINE_FUZZ_DIR}/regressions/${name}/*)
    file(GLOB matched LIST_DIRECTORIES false CONFIGURE_DEPENDS ${pattern})
    list(APPEND inputs ${matched})
  endforeach()
  list(REMOVE_DUPLICATES inputs)
  list(SORT inputs)
  if(NOT inputs)
    message(FATAL_ERROR "fuzz target ${name}: no seed inputs")
  endif()
  if(ENGINE_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} ${FUZZ_SOURCES})
    if(ENGINE_FUZZ_RUNTIME)
      target_sources(${exe} PRIVATE ${ENGINE_FUZZ_DIR}/driver_main.cpp)
    else()
      target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    endif()
    list(JOIN inputs "\n" listing)
    file(WRITE ${CMAKE_BINARY_DIR}/fuzz/${name}.seeds "${listing}\n")
    add_dependencies(fuzz_targets ${exe})
  else()
    set(exe fuzz_${name}_replay)
    add_executable(${exe} ${FUZZ_SOURCES} ${ENGINE_FUZZ_DIR}/replay_main.cpp)
    add_test(NAME fuzz_${name} COMMAND ${exe} ${inputs})
    set_tests_properties(fuzz_${name} PROPERTIES
      LABELS fuzz
      TIMEOUT 300
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${ENGINE_TEST_LSAN_SUPPRESSIONS}")
  endif()
  target_include_directories(${exe} PRIVATE ${ENGINE_FUZZ_DIR} ${FUZZ_INCLUDES})
  target_link_libraries(${exe} PRIVATE engine::core ${FUZZ_LIBRARIES})
endfunction()

if(ENGINE_FUZZ)
  add_custom_target(fuzz_targets)
endif()

set(src ${PROJECT_SOURCE_DIR})
engine_fuzz_target(scene SOURCES scene_fuzz.cpp
  SEEDS ${src}/scenes/*.json ${src}/tests/scene_errors/*.json ${src}/tests/scene_errors/includes/*.json
        ${src}/tests/golden/*.json ${src}/tests/viewer/data/*.json)
if(TARGET mesh_io)
  engine_fuzz_target(obj SOURCES obj_fuzz.cpp LIBRARIES mesh_io SEEDS ${src}/tests/golden/data/*.obj ${src}/scenes/subdivision/*.obj)
  engine_fuzz_target(mtl SOURCES mtl_fuzz.cpp LIBRARIES mesh_io SEEDS ${src}/tests/golden/data/*.mtl)
  engine_fuzz_target(ply SOURCES ply_fuzz.cpp LIBRARIES mesh_io)
  engine_fuzz_target(stl SOURCES stl_fuzz.cpp LIBRARIES mesh_io)
endif()
if(TARGET character_core)
  engine_fuzz_target(gltf SOURCES gltf_fuzz.cpp LIBRARIES character_core
    SEEDS ${src}/tests/character/data/*/*.gltf ${src}/tests/character/data/*/*.glb)
  engine_fuzz_target(bvh SOURCES bvh_fuzz.cpp LIBRARIES character_core
    SEEDS ${src}/tests/character/data/*/*.bvh)
endif()
if(TARGET terrain_generator)
  engine_fuzz_target(heightmap SOURCES heightmap_fuzz.cpp LIBRARIES terrain_generator)
endif()
if(TARGET fic)
  engine_fuzz_target(fic SOURCES fic_fuzz.cpp LIBRARIES fic
    INCLUDES ${src}/plugins/libs/fic/src SEEDS ${ENGINE_FUZZ_DIR}/seeds/fic/*)
  engine_fuzz_target(fic_imageio SOURCES fic_imageio_fuzz.cpp ${src}/plugins/libs/fic/imageio/fic_imageio.cpp
    LIBRARIES fic OpenImageIO::OpenImageIO INCLUDES ${src}/plugins/libs/fic/src SEEDS ${ENGINE_FUZZ_DIR}/seeds/fic/*)
endif()
