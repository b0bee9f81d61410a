find_package(nlohmann_json REQUIRED)

# The sweep model without running anything: file format, grid, metrics by key path, resume bookkeeping.
ntvarm_add_test(test_sweep_model sweep
  SOURCES test_sweep_model.cpp
  LIBS ntvarm_launch
  TIMEOUT 60)
target_compile_definitions(test_sweep_model PRIVATE NTVARM_SWEEP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                                   NTVARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# `ntv sweep` with the local executor: failing points, resume after a kill, the figures.
ntvarm_add_test(test_sweep_run sweep
  SOURCES test_sweep_run.cpp
  LIBS nlohmann_json::nlohmann_json
  TIMEOUT 300)
target_compile_definitions(test_sweep_run PRIVATE NTVARM_SWEEP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(test_sweep_run PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(test_sweep_run ntv plant_node controller_node)

# The slurm executor on a real single-node cluster the test starts (munged, slurmctld, slurmd) against the
# local executor: the same sweep.csv. Skipped (77) with the reason where Slurm cannot run.
add_test(NAME sweep_slurm_array
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_slurm.py $<TARGET_FILE:ntv>
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(sweep_slurm_array PROPERTIES LABELS sweep SKIP_RETURN_CODE 77 TIMEOUT 300)

# The figure script on synthetic sweep folders (no simulation needed).
add_test(NAME plot_sweep COMMAND /usr/bin/python3 -m unittest tests/sweep/test_plot_sweep.py
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(plot_sweep PROPERTIES LABELS sweep TIMEOUT 120)
