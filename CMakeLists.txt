cmake_minimum_required(VERSION 3.22)
project(ntvarm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every executable lands in build/bin so scripts and tests find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(NTVARM_BUILD_TESTS "Build the test suite" ON)
option(NTVARM_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

set(NTVARM_ROBOTS_DIR ${CMAKE_SOURCE_DIR}/robots)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(idl)
add_subdirectory(transport)
add_subdirectory(node_common)
add_subdirectory(plant_node)
add_subdirectory(controller_node)
add_subdirectory(estimator_node)
add_subdirectory(recorder)
add_subdirectory(tools)

if(NTVARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(NTVARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
