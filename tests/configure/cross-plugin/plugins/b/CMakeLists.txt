engine_add_plugin(b SOURCES b.cpp LIBRARIES a_core)
