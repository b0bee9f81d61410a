# ntvarm_node_common: what every node executable shares (shutdown on signals, log set-up, strict YAML reading,
# the real-time scheduling set-up).
add_library(ntvarm_node_common STATIC src/stop_flag.cpp src/node_logging.cpp src/yaml_fields.cpp src/yaml_checks.cpp
                                      src/realtime_setup.cpp src/summary_file.cpp
                                      src/priority_inheritance_mutex.cpp src/config_archives.cpp)
target_include_directories(ntvarm_node_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_node_common PUBLIC ntvarm_core spdlog::spdlog yaml-cpp)

# ntvarm_node_bus: what the node executables share on top of the transport (which the DDS-free users of
# ntvarm_node_common do not link): the common command-line options, the options generated from a declared
# configuration and the NodeStatus writer.
add_library(ntvarm_node_bus STATIC src/common_node_options.cpp src/node_status_writer.cpp src/config_options.cpp)
target_link_libraries(ntvarm_node_bus PUBLIC ntvarm_node_common ntvarm_transport ntvarm_io CLI11::CLI11)

# ntvarm_node_identity: which node wrote a sample (discovery's announced names), for the nodes' input filters.
add_library(ntvarm_node_identity STATIC src/writer_names.cpp src/peer_directory.cpp src/peer_matches.cpp
                                        src/observers.cpp)
target_link_libraries(ntvarm_node_identity PUBLIC ntvarm_node_common ntvarm_transport)
