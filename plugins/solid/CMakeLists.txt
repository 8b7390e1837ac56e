# The solid plugin (docs/solid-modelling.md): "solid.vdb", a level set read back as a solid
# and rendered as its B-rep.
if(NOT (TARGET brep AND TARGET levelset))
  message(FATAL_ERROR "The solid plugin needs the brep and levelset libraries, that is CGAL 5.5 and OpenVDB "
                      "(tools/install-deps installs them); or configure with -DENGINE_WITH_SOLID=OFF to build without it.")
endif()
engine_add_plugin(solid SOURCES src/plugin.cpp LIBRARIES brep levelset)
