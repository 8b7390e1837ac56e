# The OpenGL backend and the viewer: agreement with the Embree renderer, backend behaviour,
# and the viewer command (headless and, under Xvfb, in a window).

# Mesa leaks inside its own libraries (tests/support/lsan.supp).
set(viewer_lsan "LSAN_OPTIONS=suppressions=${ENGINE_TEST_LSAN_SUPPRESSIONS}")
add_library(gl_test_support STATIC gl_support.cpp)
target_include_directories(gl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gl_test_support PUBLIC engine_gl engine::core)
target_compile_definitions(gl_test_support PRIVATE ENGINE_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")

if(ENGINE_SCENE_PLUGINS_BUILT)
  engine_add_test(viewer_tests
    SOURCES agreement_test.cpp backend_test.cpp skinning_test.cpp
    LIBRARIES gl_test_support engine_test_support viewer_support
    DEFINITIONS ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEPENDS engine_plugins
    LABELS opengl
    SHARDS 3
    ENVIRONMENT "${viewer_lsan}")
endif()

# The viewer command, headless and in a window.
if(TARGET shapes)
  set(viewer_command_definitions
    VIEWER_BINARY="$<TARGET_FILE:viewer>"
    ENGINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VIEWER_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output/viewer")
  engine_add_test(viewer_cli_tests
    SOURCES viewer_cli_test.cpp
    LIBRARIES engine::core engine_test_support
    DEFINITIONS ${viewer_command_definitions}
    DEPENDS viewer
    LABELS opengl
    ENVIRONMENT "${viewer_lsan}")
  # One at a time: two xvfb-run -a started together can pick the same display number.
  engine_add_test(viewer_window_tests
    SOURCES window_test.cpp
    LIBRARIES engine::core engine_test_support
    DEFINITIONS ${viewer_command_definitions}
    DEPENDS viewer
    LABELS xvfb
    ENVIRONMENT "${viewer_lsan}"
    RUN_SERIAL)
endif()
