# The character plugin (docs/characters.md): glTF 2.0 import (tinygltf, in gltf_import.cpp
# only: it is heavy to compile), BVH motion capture import, the animation jobs and the "character" geometry. The import and
# the jobs are a static library of their own so that the tests and the benchmark run exactly
# the plugin's code.
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h)
if(NOT TINYGLTF_INCLUDE_DIR)
  message(FATAL_ERROR "plugins/character needs tinygltf (Debian: libtinygltf-dev), or -DENGINE_WITH_CHARACTER=OFF")
endif()
add_library(character_core STATIC character_asset.cpp animation_jobs.cpp skinning_jobs.cpp ik_jobs.cpp foot_planting.cpp gltf_import.cpp gltf_texture.cpp bvh_import.cpp bvh_writer.cpp retarget.cpp)
target_include_directories(character_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(character_core PRIVATE ${TINYGLTF_INCLUDE_DIR})
target_link_libraries(character_core PUBLIC engine::core PRIVATE nlohmann_json::nlohmann_json)
# The skinning loops are compiled twice (skinning_jobs.cpp: SSE and AVX2) and must give the
# same bits on every machine: no fused multiply-adds. Nothing reads errno, and without it
# square roots vectorise.
target_compile_options(character_core PRIVATE -ffp-contract=off -fno-math-errno)

engine_add_plugin(character SOURCES character.cpp character_layers.cpp planting_keys.cpp skinned_shape.cpp LIBRARIES character_core subdivision)
