find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/find_mujoco.cmake)

add_executable(bench_dynamics bench_dynamics.cpp)
target_link_libraries(bench_dynamics PRIVATE ntvarm_io ntvarm_core benchmark::benchmark ${orocos_kdl_LIBRARIES}
                                             mujoco::mujoco)
target_include_directories(bench_dynamics PRIVATE ${orocos_kdl_INCLUDE_DIRS})

find_package(nlohmann_json REQUIRED)
# --full runs the node set the launcher library builds (node_set), --robots several plant/controller pairs.
add_executable(bench_loop bench_loop.cpp full_node_set.cpp full_lockstep.cpp multi_robot.cpp)
target_link_libraries(bench_loop PRIVATE ntvarm_launch ntvarm_transport CLI11::CLI11 nlohmann_json::nlohmann_json)
# bench_loop starts these programs from build/bin.
add_dependencies(bench_loop plant_node ntvarm_pd_peer controller_node estimator_node recorder wire_node viz_node)
# --viz runs bench/viz_subscriber.mjs with the npm clients of tests/js.
target_compile_definitions(bench_loop PRIVATE NTVARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# bench_recorder: record rate of `recorder record` against a null subscriber, replay timing of `recorder play`.
add_executable(bench_recorder bench_recorder.cpp)
target_link_libraries(bench_recorder PRIVATE ntvarm_recorder CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(bench_recorder recorder)

# bench_plant: one Bullet step per robot (the timing the plant tests used to print without checking it).
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE ntvarm_sim ntvarm_io benchmark::benchmark)

# bench_python_controller: Controller::update() of a Python law (the node's embedded interpreter) against
# the C++ pd_gravity.
add_executable(bench_python_controller bench_python_controller.cpp)
target_link_libraries(bench_python_controller PRIVATE ntvarm_python_controller ntvarm_io CLI11::CLI11
                                                      nlohmann_json::nlohmann_json)
target_compile_definitions(bench_python_controller PRIVATE NTVARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(TARGET _ntvarm)
  add_dependencies(bench_python_controller _ntvarm)
endif()
