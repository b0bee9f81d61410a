include(${PROJECT_SOURCE_DIR}/cmake/find_mujoco.cmake)
ntvarm_add_test(test_mujoco_dynamics dynamics SOURCES test_mujoco_dynamics.cpp LIBS ntvarm_io ntvarm_core mujoco::mujoco)
