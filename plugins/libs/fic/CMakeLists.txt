# fic: fractal image compression (docs/fic.md) — the encoder, the decoder and the .fic file
# format, as a static library that the fic tool, the tests and the benchmark link
# (include <fic/...>).
add_library(fic STATIC
  src/arithmetic_coder.cpp src/crc32.cpp src/feature_tree.cpp src/isometry.cpp src/ifs.cpp src/plane.cpp
  src/colour.cpp src/plane_encoder.cpp src/encoder.cpp src/decoder.cpp src/file_format.cpp)
target_include_directories(fic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fic PUBLIC engine::core PRIVATE OpenImageIO::OpenImageIO)

# The test images of the fic tests and benchmark, in the repository so that a fresh clone
# tests itself (tests/data/images: their source and licences are beside them).
set(FIC_TEST_IMAGES "${PROJECT_SOURCE_DIR}/tests/data/images" CACHE PATH "Folder of the fic tests' and benchmark's images (camera_512.png, ...)")

# fic.imageio.so: the OpenImageIO input plugin (docs/fic.md, "OpenImageIO plugin"). OIIO finds
# plugins by name, <format>.imageio.so, in the folders of its plugin_searchpath attribute or of
# $OIIO_LIBRARY_PATH. It goes into build/plugins/imageio, beside (not among) the engine's
# plugins, which the engine adds to that search path when it loads its plugin folders.
set(FIC_IMAGEIO_OUTPUT_DIRECTORY ${ENGINE_PLUGIN_OUTPUT_DIRECTORY}/imageio CACHE INTERNAL "")
add_library(fic_imageio MODULE imageio/fic_imageio.cpp)
target_link_libraries(fic_imageio PRIVATE fic OpenImageIO::OpenImageIO)
# Built by default although its folder is not (plugins/libs/CMakeLists.txt): scenes may use .fic
# image textures without naming anything that would build it.
set_target_properties(fic_imageio PROPERTIES
  EXCLUDE_FROM_ALL FALSE
  PREFIX ""
  OUTPUT_NAME fic.imageio
  LIBRARY_OUTPUT_DIRECTORY ${FIC_IMAGEIO_OUTPUT_DIRECTORY})
target_link_options(fic_imageio PRIVATE -Wl,--no-undefined)
