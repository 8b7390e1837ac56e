find_package(tinyobjloader REQUIRED)
engine_add_plugin(mesh
  SOURCES mesh.cpp import_report.cpp text_file.cpp obj_loader.cpp ply_reader.cpp stl_reader.cpp point_cloud.cpp
  LIBRARIES tinyobjloader::tinyobjloader sphere_set)
