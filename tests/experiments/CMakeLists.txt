find_package(nlohmann_json REQUIRED)
# Runs every thesis experiment (`ntv experiment all`) once and checks, per experiment, that each claim came out
# as the repository documents and that its figures decode and are not blank.
ntvarm_add_test(test_experiments experiments
  SOURCES test_experiments.cpp
  LIBS ntvarm_launch nlohmann_json::nlohmann_json
  TIMEOUT 900)
target_compile_definitions(test_experiments PRIVATE NTVARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(test_experiments PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(test_experiments ntv plant_node controller_node estimator_node recorder)

ntvarm_add_test(test_claims experiments SOURCES test_claims.cpp LIBS ntvarm_launch nlohmann_json::nlohmann_json)

# The figure script on synthetic experiment folders of every kind (no simulation needed).
add_test(NAME plot_experiment COMMAND /usr/bin/python3 -m unittest tests/experiments/test_plot_experiment.py
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(plot_experiment PROPERTIES LABELS experiments TIMEOUT 300)
