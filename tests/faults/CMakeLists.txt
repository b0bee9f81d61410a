# Faults injected into the launched node set (controller, estimator and plant killed mid-run).
find_package(nlohmann_json REQUIRED)

ntvarm_add_test(test_faults faults SOURCES test_faults.cpp
                LIBS ntvarm_transport nlohmann_json::nlohmann_json TIMEOUT 600)
target_include_directories(test_faults PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(test_faults ntv plant_node controller_node estimator_node)
target_compile_definitions(test_faults PRIVATE NTVARM_SCENARIOS_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_dependencies(test_faults recorder wire_node)

# A dead observer (recorder, estimator) or loop peer (controller) does not stall the loop.
ntvarm_add_test(test_dead_observers faults SOURCES test_dead_observers.cpp
                LIBS ntvarm_transport nlohmann_json::nlohmann_json TIMEOUT 300)
target_include_directories(test_dead_observers PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(test_dead_observers ntv plant_node controller_node estimator_node recorder)

# Failed runs say so (summary "success", "failure", the exit code); bad scenarios are refused before start.
ntvarm_add_test(test_failed_runs faults SOURCES test_failed_runs.cpp
                LIBS ntvarm_transport nlohmann_json::nlohmann_json TIMEOUT 180)
target_include_directories(test_failed_runs PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_failed_runs PRIVATE NTVARM_SCENARIOS_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_dependencies(test_failed_runs ntv plant_node controller_node)
