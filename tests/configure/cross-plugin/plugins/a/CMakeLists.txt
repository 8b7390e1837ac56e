add_library(a_core STATIC a.cpp)
engine_add_plugin(a SOURCES a.cpp LIBRARIES a_core)
