find_package(nlohmann_json REQUIRED)

# `ntv launch` of a robot given as a reduced URDF tree (robot: {file, lock}).
ntvarm_add_test(test_locked_gripper_run robots
  SOURCES test_locked_gripper_run.cpp
  LIBS ntvarm_transport nlohmann_json::nlohmann_json
  TIMEOUT 300)
target_compile_definitions(test_locked_gripper_run PRIVATE NTVARM_TEST_ROBOTS_DIR="${CMAKE_SOURCE_DIR}/robots/test")
target_include_directories(test_locked_gripper_run PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(test_locked_gripper_run ntv plant_node controller_node)

# Scenarios whose robot: is a robot specification (lock, chain, strict).
ntvarm_add_test(test_robot_scenarios robots SOURCES test_robot_scenarios.cpp LIBS ntvarm_launch ntvarm_io)
target_compile_definitions(test_robot_scenarios PRIVATE NTVARM_ROBOTS_DIR="${CMAKE_SOURCE_DIR}/robots")
