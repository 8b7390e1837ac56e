# The csg plugin (docs/csg.md) on the csg_core library. "representation": "brep" renders a
# solid's B-rep instead of its exact tree; that needs the csg_brep library (CGAL and OpenVDB).
# Without it the plugin is built with brep_shape_unavailable.cpp, which makes such a scene an
# error at the key.
if(TARGET csg_brep)
  engine_add_plugin(csg SOURCES src/plugin.cpp src/brep_shape.cpp LIBRARIES csg_core csg_brep)
else()
  message(STATUS "csg plugin: without B-rep support (\"representation\": \"brep\"): the csg_brep library is left out")
  engine_add_plugin(csg SOURCES src/plugin.cpp src/brep_shape_unavailable.cpp LIBRARIES csg_core)
endif()
