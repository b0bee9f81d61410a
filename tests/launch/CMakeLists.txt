find_package(nlohmann_json REQUIRED)

ntvarm_add_test(test_launch_config launch
  SOURCES test_scenario.cpp test_scenario_overrides.cpp test_node_set.cpp test_run_metrics.cpp
          test_delivery.cpp test_placement.cpp test_recording_contents.cpp test_scenario_checks.cpp
          test_child_process.cpp
          test_run_verdict.cpp
  LIBS ntvarm_launch ntvarm_mcap ntvarm_transport
  TIMEOUT 60)
target_compile_definitions(test_launch_config PRIVATE NTVARM_SCENARIOS_DIR="${CMAKE_SOURCE_DIR}/scenarios")

# The declarations seen from outside: a controller defined in a test, the generated docs, the YAML snippets.
ntvarm_add_test(test_launch_docs launch
  SOURCES test_custom_controller.cpp test_docs.cpp
  LIBS ntvarm_launch
  TIMEOUT 60)
target_compile_definitions(test_launch_docs PRIVATE NTVARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Runs `ntv launch` on short scenarios: the run folder, a node killed mid-run, Ctrl-C.
ntvarm_add_test(test_launch_run launch
  SOURCES test_launch_run.cpp
  LIBS ntvarm_transport nlohmann_json::nlohmann_json
  TIMEOUT 180)
target_compile_definitions(test_launch_run PRIVATE NTVARM_SCENARIOS_DIR="${CMAKE_SOURCE_DIR}/scenarios")
target_include_directories(test_launch_run PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(test_launch_run ntv plant_node controller_node estimator_node recorder wire_node)

# bench/launch_ab.py (each build's own `ntv launch`, interleaved), on one build under two labels.
# Debian's interpreter, whose pytest install-deps installs (python/CMakeLists.txt picks the same).
set(NTVARM_LAUNCH_AB_PYTHON ${NTVARM_PYTHON_EXECUTABLE})
if(NOT NTVARM_LAUNCH_AB_PYTHON)
  set(NTVARM_LAUNCH_AB_PYTHON /usr/bin/python3)
endif()
add_test(NAME launch_ab COMMAND ${NTVARM_LAUNCH_AB_PYTHON} -m pytest -q -p no:cacheprovider
                                ${CMAKE_CURRENT_SOURCE_DIR}/test_launch_ab.py)
set_tests_properties(launch_ab PROPERTIES LABELS launch TIMEOUT 300
                     ENVIRONMENT "NTVARM_BUILD_DIR=${CMAKE_BINARY_DIR}")
