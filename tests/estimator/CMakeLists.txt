ntvarm_add_test(test_estimators estimator SOURCES test_estimators.cpp arm_data.cpp LIBS ntvarm_core)
ntvarm_add_test(test_estimation_scenarios estimator SOURCES test_estimation_scenarios.cpp arm_data.cpp
                bullet_data.cpp LIBS ntvarm_core ntvarm_sim)
