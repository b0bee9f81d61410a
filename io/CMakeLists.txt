# ntvarm_io: everything that reads files into core types (URDF robot descriptions, robot names).
file(GLOB NTVARM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ntvarm_io STATIC ${NTVARM_IO_SOURCES})
target_include_directories(ntvarm_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_io PUBLIC ntvarm_core PRIVATE PkgConfig::URDFDOM yaml-cpp)
# Robots shipped as files (robots/*.urdf) are found by name through this directory.
target_compile_definitions(ntvarm_io PRIVATE NTVARM_ROBOTS_DIR="${NTVARM_ROBOTS_DIR}")
set_target_properties(ntvarm_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
