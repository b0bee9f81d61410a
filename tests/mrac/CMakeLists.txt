ntvarm_add_test(mrac_test control
  SOURCES rk4_test.cpp first_order_lti_mrac_test.cpp multivariable_mrac_test.cpp mrac_experiments_test.cpp
  LIBS ntvarm_core
  TIMEOUT 60)
