find_package(tinyobjloader REQUIRED)
# The file readers (OBJ and MTL, PLY, STL) as a static library of their own, so that the fuzz
# targets (tests/fuzz) run exactly the plugin's code.
add_library(mesh_io STATIC import_report.cpp text_file.cpp obj_loader.cpp obj_cage.cpp ply_reader.cpp stl_reader.cpp)
target_include_directories(mesh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mesh_io PUBLIC engine::core subdivision PRIVATE tinyobjloader::tinyobjloader)
engine_add_plugin(mesh
  SOURCES mesh.cpp point_cloud.cpp
  LIBRARIES mesh_io sphere_set)
