ntvarm_add_test(test_trajectory control SOURCES test_trajectory.cpp LIBS ntvarm_core)
ntvarm_add_test(test_controllers control SOURCES test_controllers.cpp LIBS ntvarm_core)
ntvarm_add_test(test_adaptive_controllers control SOURCES test_adaptive_controllers.cpp LIBS ntvarm_core)
ntvarm_add_test(test_controller_factory control SOURCES test_controller_factory.cpp test_controller_registry.cpp
                LIBS ntvarm_core)
