# ntvarm_sim: the manipulator simulated by Bullet's Featherstone multibody (double precision), no DDS.
# FindBullet would pick the float32 build and Bullet's own BulletConfig.cmake has broken paths on Debian, so the
# pkg-config module of the double-precision build is used (it adds -DBT_USE_DOUBLE_PRECISION).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

add_library(ntvarm_sim STATIC src/bullet_arm.cpp src/principal_inertia.cpp)
target_include_directories(ntvarm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Bullet stays private: the public header only speaks Eigen and the ntvarm model.
target_link_libraries(ntvarm_sim PUBLIC ntvarm_core PRIVATE PkgConfig::BULLET)
set_target_properties(ntvarm_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
