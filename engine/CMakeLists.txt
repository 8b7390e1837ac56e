# The engine core: one shared library that the applications and every plugin link against,
# so that all of them share one registry and one set of engine types.
file(GLOB ENGINE_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/plugin_host/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/render/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/image/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/backends/embree/*.cpp)

add_library(engine_core SHARED ${ENGINE_CORE_SOURCES})
add_library(engine::core ALIAS engine_core)
target_include_directories(engine_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(engine_core
  PUBLIC glm::glm
  PRIVATE embree OpenImageIO::OpenImageIO TBB::tbb nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} Threads::Threads)
# GLM_FORCE_INLINE: GCC left glm::normalize and some vector operators out of line in the render
# code's unity batches (5% of a path-traced Cornell box's samples in the call alone); inlined,
# the render takes about 4% less processor time, with the same image bit for bit.
target_compile_definitions(engine_core PRIVATE ENGINE_VERSION="${PROJECT_VERSION}" GLM_FORCE_INLINE)
target_link_options(engine_core PRIVATE -Wl,--no-undefined)

add_subdirectory(apps/render)
add_subdirectory(backends/opengl)
add_subdirectory(apps/viewer)
