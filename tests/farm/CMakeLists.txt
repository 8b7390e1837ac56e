# tools/farm end to end: the task lists on local worker processes (label farm), and on a real
# one-node Slurm cluster that tools/slurm-local-cluster starts (label slurm; skipped without
# Slurm and munge, failed without them when CI=true). Both compare every image with a local
# render of the same frame, byte for byte.
find_package(Python3 COMPONENTS Interpreter)
if(TARGET shapes AND Python3_Interpreter_FOUND)
  foreach(suite local slurm)
    add_test(NAME farm_${suite}
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/farm_test.py ${suite}
        --render $<TARGET_FILE:render> --source ${PROJECT_SOURCE_DIR}
        --output ${CMAKE_BINARY_DIR}/test-output/farm/${suite})
  endforeach()
  set_tests_properties(farm_local PROPERTIES LABELS farm TIMEOUT 300)
  # One at a time: the cluster's node has every core, and its jobs would compete with other tests'.
  set_tests_properties(farm_slurm PROPERTIES LABELS "farm;slurm" SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 600)
elseif(TARGET shapes)
  message(WARNING "Tests: no Python 3 interpreter, so the farm tests are left out (tools/install-deps installs python3)")
endif()
