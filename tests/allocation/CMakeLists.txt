# Per-frame code that must not allocate. A binary of its own because it replaces the global
# operator new (the replacement serves every library of the process, the engine's included).
engine_add_test(allocation_tests
  SOURCES allocation_test.cpp counting_allocator.cpp
  LIBRARIES engine::core)
