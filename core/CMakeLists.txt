# ntvarm_core: the pure library (model, dynamics, control, estimation, trajectory, MRAC). No I/O, no DDS, no
# Bullet. Every .cpp under src/ belongs to it.
file(GLOB_RECURSE NTVARM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ntvarm_core STATIC ${NTVARM_CORE_SOURCES})
target_include_directories(ntvarm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_core PUBLIC Eigen3::Eigen)
set_target_properties(ntvarm_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
