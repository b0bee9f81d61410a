# wire_node: the impairing relay between the plant side and the nodes behind it (see README.md).
#  - ntvarm_wire: the impairment models, their settings and configuration, the lockstep link and the realtime
#    release queue; pure and seeded (no DDS calls; the message types only for their names).
#  - ntvarm_wire_node: the relays and the node on the DDS bus.
#  - build/bin/wire_node.
find_package(nlohmann_json REQUIRED)

add_library(ntvarm_wire STATIC
  src/random_stream.cpp
  src/distribution.cpp
  src/delay_model.cpp
  src/random_loss.cpp
  src/gilbert_elliott.cpp
  src/reordering.cpp
  src/state_noise.cpp
  src/rate_limit.cpp
  src/impairment_settings.cpp
  src/impairment_chain.cpp
  src/message_types.cpp
  src/wire_config.cpp)
target_include_directories(ntvarm_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_wire PUBLIC ntvarm_msgs ntvarm_node_common)

add_library(ntvarm_wire_node STATIC src/relay.cpp src/loop_relay.cpp src/wire_node.cpp)
target_link_libraries(ntvarm_wire_node PUBLIC ntvarm_wire ntvarm_transport PRIVATE ntvarm_node_bus ntvarm_node_identity
                                                                        nlohmann_json::nlohmann_json)

add_executable(wire_node main.cpp)
target_link_libraries(wire_node PRIVATE ntvarm_wire_node ntvarm_node_bus CLI11::CLI11)
