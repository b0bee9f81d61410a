# ntvarm_controller_host: the DDS-free part (ControllerHost, the node's controller types), testable in-process.
add_library(ntvarm_controller_host STATIC src/controller_host.cpp src/node_controllers.cpp src/unhosted_python.cpp
                                         src/adaptive_state_file.cpp)
target_include_directories(ntvarm_controller_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_controller_host PUBLIC ntvarm_core)

# ntvarm_controller_node: configuration (YAML), command log and the DDS loop; the executable is a thin front.
find_package(nlohmann_json REQUIRED)
add_library(ntvarm_controller_node STATIC src/node_config.cpp src/command_log.cpp src/controller_node.cpp src/node_summary.cpp)
target_link_libraries(ntvarm_controller_node PUBLIC ntvarm_controller_host ntvarm_transport ntvarm_node_common ntvarm_node_identity
                                             PRIVATE ntvarm_node_bus spdlog::spdlog nlohmann_json::nlohmann_json)

# ntvarm_python_controller: controller type `python` through an embedded interpreter, linked into the node
# executable only (the launcher and the tests of the host do not carry libpython).
if(EXISTS /usr/bin/python3 AND NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Embed REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
add_library(ntvarm_python_controller STATIC src/embedded_python.cpp src/python_controller.cpp)
target_link_libraries(ntvarm_python_controller PUBLIC ntvarm_controller_host PRIVATE pybind11::embed)
# Where the law finds `import ntvarm` (python/CMakeLists.txt builds the package there).
target_compile_definitions(ntvarm_python_controller PRIVATE
                           NTVARM_PYTHON_PACKAGE_DIR="${CMAKE_BINARY_DIR}/python")

add_executable(controller_node main.cpp)
target_link_libraries(controller_node PRIVATE ntvarm_controller_node ntvarm_python_controller ntvarm_io ntvarm_node_bus
                                              CLI11::CLI11 spdlog::spdlog)
