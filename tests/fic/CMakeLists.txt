# Tests of the fractal image compression library (plugins/libs/fic) and the fic command:
# decoding converges from any start, the maps are contractive, reported and decoded PSNR
# agree, resolution independence, colour, the arithmetic coder, and broken files.
if(NOT TARGET fic)
  return()
endif()
engine_add_test(fic_tests
  SOURCES codec_test.cpp format_test.cpp cli_test.cpp
  LIBRARIES fic engine::core
  INCLUDES ${PROJECT_SOURCE_DIR}/plugins/libs/fic/src
  DEFINITIONS
    FIC_TEST_IMAGES="${FIC_TEST_IMAGES}"
    FIC_BINARY="$<TARGET_FILE:fic-tool>"
    FIC_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/fic"
  DEPENDS fic-tool
  LABELS fic
  SHARDS 2)

# The OpenImageIO plugin fic.imageio.so: reading .fic files through OIIO, decode size hints,
# broken files, and a .fic image texture in a rendered scene. Under AddressSanitizer the
# system's (uninstrumented) iinfo and oiiotool load the instrumented plugin only with the ASan
# runtime preloaded.
set(fic_tool_preload "")
if(ENGINE_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE fic_tool_preload OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
engine_add_test(fic_imageio_tests
  SOURCES imageio_test.cpp
  LIBRARIES fic engine::core engine_test_support OpenImageIO::OpenImageIO
  DEFINITIONS
    FIC_TEST_IMAGES="${FIC_TEST_IMAGES}"
    FIC_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/fic"
    FIC_IMAGEIO_DIR="${FIC_IMAGEIO_OUTPUT_DIRECTORY}"
    FIC_TOOL_PRELOAD="${fic_tool_preload}"
    ENGINE_PLUGIN_DIR="${ENGINE_PLUGIN_OUTPUT_DIRECTORY}"
  DEPENDS fic_imageio shapes
  LABELS fic)
