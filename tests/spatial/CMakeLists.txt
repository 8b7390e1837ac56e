# Tests of the spatial query library (plugins/libs/spatial) against brute force.
if(TARGET spatial)
  engine_add_test(spatial_tests
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/spatial_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/closed_mesh_octree_test.cpp
            ${CMAKE_CURRENT_SOURCE_DIR}/polygon_bsp_test.cpp
    LIBRARIES spatial engine::core
    INCLUDES ${PROJECT_SOURCE_DIR}/tests/solid  # test_shapes.h: the torus mesh
    LABELS spatial)
endif()
