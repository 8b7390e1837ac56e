engine_add_plugin(shapes
  SOURCES shapes.cpp sphere.cpp primitives.cpp inline_mesh.cpp)
