ntvarm_add_test(test_performance_adaptive control SOURCES test_performance_adaptive.cpp LIBS ntvarm_core
                TIMEOUT 120)
ntvarm_add_test(test_stability_map control SOURCES test_stability_map.cpp LIBS ntvarm_core TIMEOUT 120)
