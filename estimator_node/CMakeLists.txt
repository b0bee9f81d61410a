# ntvarm_estimator_pairing: the DDS-free part (pairing states with applied commands by step), testable
# in-process. ntvarm_estimator_node: the DDS loop; the executable is a thin front.
add_library(ntvarm_estimator_pairing STATIC src/sample_pairing.cpp)
target_include_directories(ntvarm_estimator_pairing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_estimator_pairing PUBLIC ntvarm_core)

find_package(nlohmann_json REQUIRED)
add_library(ntvarm_estimator_node STATIC src/estimator_node.cpp src/estimate_log.cpp src/node_summary.cpp)
target_link_libraries(ntvarm_estimator_node PUBLIC ntvarm_estimator_pairing ntvarm_transport ntvarm_node_common ntvarm_node_identity
                                            PRIVATE ntvarm_node_bus spdlog::spdlog nlohmann_json::nlohmann_json)

add_executable(estimator_node main.cpp)
target_link_libraries(estimator_node PRIVATE ntvarm_estimator_node ntvarm_io ntvarm_node_bus CLI11::CLI11 spdlog::spdlog)
