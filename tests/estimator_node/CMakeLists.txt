# The estimator node: pairing in-process; the node over DDS with plant_node and controller_node (lockstep).
ntvarm_add_test(test_estimator_node estimator SOURCES test_sample_pairing.cpp test_estimator_node_dds.cpp
                LIBS ntvarm_estimator_pairing ntvarm_transport TIMEOUT 400)
target_compile_definitions(test_estimator_node PRIVATE
  NTVARM_ESTIMATOR_NODE_BIN="$<TARGET_FILE:estimator_node>"
  NTVARM_CONTROLLER_NODE_BIN="$<TARGET_FILE:controller_node>"
  NTVARM_PLANT_NODE_BIN="$<TARGET_FILE:plant_node>")
add_dependencies(test_estimator_node estimator_node controller_node plant_node)
# Simulated seconds of the no-excitation run (60 s took 22-33 s of wall time on 2 loaded cores).
target_compile_definitions(test_estimator_node PRIVATE NTVARM_HOLD_SECONDS=60.0)
# The estimate log's text against printf's %.12g and the ostream formatting it replaced.
ntvarm_add_test(test_estimate_log estimator SOURCES test_estimate_log.cpp LIBS ntvarm_estimator_node)
