# Faults injected into the launched node set (controller, estimator and plant killed mid-run).
find_package(nlohmann_json REQUIRED)

ntvarm_add_test(test_faults faults SOURCES test_faults.cpp
                LIBS ntvarm_transport nlohmann_json::nlohmann_json TIMEOUT 600)
target_include_directories(test_faults PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(test_faults ntv plant_node controller_node estimator_node)
target_compile_definitions(test_faults PRIVATE NTVARM_SCENARIOS_DIR="${CMAKE_SOURCE_DIR}/scenarios")
add_dependencies(test_faults recorder wire_node)
