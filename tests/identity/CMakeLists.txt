find_package(nlohmann_json REQUIRED)

# Node identity, run isolation and requests, end to end through `ntv launch`: a flooded lockstep run equals
# the clean one, two launches on one domain stay apart, scheduled switches land on their step, requests under
# load are answered and applied once.
ntvarm_add_test(test_identity identity
  SOURCES test_identity.cpp loop_flooder.cpp
  LIBS ntvarm_node_identity ntvarm_transport nlohmann_json::nlohmann_json
  TIMEOUT 300)
target_compile_definitions(test_identity PRIVATE NTVARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(test_identity PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(test_identity ntv plant_node controller_node estimator_node recorder wire_node)

# PeerDirectory with two runs on one domain that use the same node names.
ntvarm_add_test(test_peer_directory identity
  SOURCES test_peer_directory.cpp
  LIBS ntvarm_node_identity ntvarm_node_bus)

# Named observers (node::Observer): READY waits for their readers by name, so a late, volatile observer
# still gets the controller's READY status; the recorder's reader a node's writer waits for records it.
ntvarm_add_test(test_named_observers identity
  SOURCES test_named_observers.cpp
  LIBS ntvarm_node_identity ntvarm_node_bus nlohmann_json::nlohmann_json
  TIMEOUT 120)
target_compile_definitions(test_named_observers PRIVATE
  NTVARM_CONTROLLER_NODE_BIN="$<TARGET_FILE:controller_node>"
  NTVARM_RECORDER_BIN="$<TARGET_FILE:recorder>")
add_dependencies(test_named_observers controller_node recorder)

# Each loop node whose named observers never come announces FAILED, naming them, before it stops.
ntvarm_add_test(test_observer_failure identity
  SOURCES test_observer_failure.cpp
  LIBS ntvarm_controller_node ntvarm_estimator_node ntvarm_io ntvarm_transport
  TIMEOUT 120)
target_compile_definitions(test_observer_failure PRIVATE
  NTVARM_PLANT_NODE_BIN="$<TARGET_FILE:plant_node>"
  NTVARM_WIRE_NODE_BIN="$<TARGET_FILE:wire_node>")
add_dependencies(test_observer_failure plant_node wire_node)
