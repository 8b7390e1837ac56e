# anim2d: 2D animation (docs/2d-animation.md) — Beier–Neely feature-line morphing and sprite
# flipbooks composited with OpenImageIO, as a static library that the anim2d tool, the morph
# texture plugin and the tests link (include <anim2d/...>).
add_library(anim2d STATIC src/feature_lines.cpp src/morph.cpp src/sprites.cpp src/frame_sequence.cpp)
target_include_directories(anim2d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anim2d PUBLIC engine::core PRIVATE OpenImageIO::OpenImageIO)
