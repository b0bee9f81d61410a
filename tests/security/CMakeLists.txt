# DDS Security (ntv security init, secured nodes) and rogue publishers with and without it.
find_package(nlohmann_json REQUIRED)

add_executable(ntvarm_rogue_peer rogue_peer.cpp)
target_link_libraries(ntvarm_rogue_peer PRIVATE ntvarm_transport ntvarm_node_common CLI11::CLI11
                                        nlohmann_json::nlohmann_json)
set_target_properties(ntvarm_rogue_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

ntvarm_add_test(test_security_files security SOURCES test_security_files.cpp
                LIBS ntvarm_security ntvarm_transport)

ntvarm_add_test(test_security_dds security SOURCES test_security_dds.cpp
                LIBS ntvarm_security ntvarm_transport nlohmann_json::nlohmann_json TIMEOUT 400)
add_dependencies(test_security_dds plant_node ntvarm_pd_peer ntvarm_rogue_peer ntv)
