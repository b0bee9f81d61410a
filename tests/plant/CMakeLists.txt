# The Bullet plant against the analytic model: closed form of the thesis's two-link arm (Appendix A) and the
# core library's rigid-body algorithms for a six-link chain.
ntvarm_add_test(test_bullet_arm_two_link plant SOURCES test_bullet_arm_two_link.cpp LIBS ntvarm_sim)
ntvarm_add_test(test_bullet_arm_chain plant SOURCES test_bullet_arm_chain.cpp LIBS ntvarm_sim)
ntvarm_add_test(test_bullet_arm_api plant SOURCES test_bullet_arm_api.cpp LIBS ntvarm_sim)
ntvarm_add_test(test_bullet_arm_tree plant SOURCES test_bullet_arm_tree.cpp LIBS ntvarm_sim ntvarm_io)
target_compile_definitions(test_bullet_arm_tree PRIVATE NTVARM_TEST_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots/test")
