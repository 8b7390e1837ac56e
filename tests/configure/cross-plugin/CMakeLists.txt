# A project with two plugin folders where b links a library of a's folder: the configure
# must stop with engine_check_plugin_isolation's message (tests/configure/CMakeLists.txt).
cmake_minimum_required(VERSION 3.25)
project(cross_plugin LANGUAGES CXX)
list(APPEND CMAKE_MODULE_PATH ${ENGINE_PROJECT_CMAKE_DIR})
include(EnginePlugin)
add_library(engine_core INTERFACE)  # stands in for the engine library
add_library(engine::core ALIAS engine_core)
set(ENGINE_PLUGIN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
set_property(GLOBAL PROPERTY ENGINE_PLUGIN_FOLDERS ${CMAKE_CURRENT_SOURCE_DIR}/plugins/a
                                                   ${CMAKE_CURRENT_SOURCE_DIR}/plugins/b)
add_subdirectory(plugins/a)
add_subdirectory(plugins/b)
engine_check_plugin_isolation(plugins/a plugins/b)
