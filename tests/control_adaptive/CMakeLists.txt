ntvarm_add_test(test_performance_adaptive control SOURCES test_performance_adaptive.cpp LIBS ntvarm_core
                TIMEOUT 120)
