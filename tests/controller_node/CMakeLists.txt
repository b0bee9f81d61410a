# The controller node: ControllerHost and the configuration in-process; the node over DDS with plant_node
# (lockstep) and with the test playing the plant.
ntvarm_add_test(test_controller_host control SOURCES test_controller_host.cpp LIBS ntvarm_controller_host)
ntvarm_add_test(test_node_config control SOURCES test_node_config.cpp LIBS ntvarm_controller_node)
ntvarm_add_test(test_adaptive_state_file control SOURCES test_adaptive_state_file.cpp LIBS ntvarm_controller_host)
ntvarm_add_test(test_controller_node_dds control SOURCES test_controller_node_dds.cpp
                LIBS ntvarm_transport ntvarm_io TIMEOUT 240)
target_compile_definitions(test_controller_node_dds PRIVATE
  NTVARM_CONTROLLER_NODE_BIN="$<TARGET_FILE:controller_node>"
  NTVARM_PLANT_NODE_BIN="$<TARGET_FILE:plant_node>"
  NTVARM_NTV_BIN="$<TARGET_FILE:ntv>")
add_dependencies(test_controller_node_dds controller_node plant_node ntv)
