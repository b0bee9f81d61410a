# wire_node: the impairment models (statistics), the lockstep link, the configuration, and the node over DDS
# with plant_node, controller_node and the recorder as processes.
ntvarm_add_test(test_wire_models wire
                SOURCES test_impairment_models.cpp test_lockstep_link.cpp test_wire_config.cpp
                LIBS ntvarm_wire)
# The relay's schedule of run-time changes, without DDS.
ntvarm_add_test(test_relay_schedule wire SOURCES test_relay_schedule.cpp LIBS ntvarm_wire_node)

# The node over DDS (processes: wire_node, plant_node, controller_node, recorder, ntv); reads the recordings
# with the MCAP reader.
find_package(nlohmann_json REQUIRED)
ntvarm_add_test(test_wire_node_dds wire SOURCES test_wire_node_dds.cpp
                LIBS ntvarm_wire ntvarm_transport ntvarm_mcap nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(test_wire_node_dds wire_node plant_node controller_node recorder ntv)
