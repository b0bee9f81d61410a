# Several arms as keyed instances of one domain, each with its own plant_node and controller_node.
find_package(nlohmann_json REQUIRED)

ntvarm_add_test(test_multi_robot plant SOURCES test_multi_robot.cpp
                LIBS ntvarm_transport nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(test_multi_robot plant_node controller_node)
