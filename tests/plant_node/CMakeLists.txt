# The plant node over DDS, with a PD-plus-gravity controller peer in another process.
find_package(nlohmann_json REQUIRED)

ntvarm_add_test(test_plant_node plant SOURCES test_plant_node_dds.cpp
                LIBS ntvarm_transport ntvarm_node_bus nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(test_plant_node plant_node ntvarm_pd_peer)

ntvarm_add_test(test_plant_logic plant SOURCES test_plant_logic.cpp LIBS ntvarm_plant)

ntvarm_add_test(test_plant_summary plant SOURCES test_plant_summary.cpp
                LIBS ntvarm_plant nlohmann_json::nlohmann_json)

# The lockstep wait: a stopped controller is waited for, a killed one or the wait limit fails the run.
ntvarm_add_test(test_lockstep_wait plant SOURCES test_lockstep_wait.cpp
                LIBS ntvarm_transport ntvarm_node_bus nlohmann_json::nlohmann_json TIMEOUT 180)
add_dependencies(test_lockstep_wait plant_node ntvarm_pd_peer)
