find_package(tinyobjloader REQUIRED)
engine_add_plugin(mesh
  SOURCES mesh.cpp obj_loader.cpp ply_reader.cpp
  LIBRARIES tinyobjloader::tinyobjloader)
