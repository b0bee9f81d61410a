# ntvarm_controller_host: the DDS-free part (ControllerHost, the node's controller types), testable in-process.
add_library(ntvarm_controller_host STATIC src/controller_host.cpp src/node_controllers.cpp)
target_include_directories(ntvarm_controller_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_controller_host PUBLIC ntvarm_core)

# ntvarm_controller_node: configuration (YAML), command log and the DDS loop; the executable is a thin front.
find_package(nlohmann_json REQUIRED)
add_library(ntvarm_controller_node STATIC src/node_config.cpp src/command_log.cpp src/controller_node.cpp src/node_summary.cpp)
target_link_libraries(ntvarm_controller_node PUBLIC ntvarm_controller_host ntvarm_transport ntvarm_node_common ntvarm_node_identity
                                             PRIVATE ntvarm_node_bus spdlog::spdlog nlohmann_json::nlohmann_json)

add_executable(controller_node main.cpp)
target_link_libraries(controller_node PRIVATE ntvarm_controller_node ntvarm_io ntvarm_node_bus CLI11::CLI11 spdlog::spdlog)
