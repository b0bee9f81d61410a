# The Python package `ntvarm`: pybind11 bindings of the core (dynamics) and of the recorder's reader, plus
# pure-Python helpers. Built into build/python/ntvarm (PYTHONPATH=build/python), installed by
# `cmake --install build` into the interpreter's site-packages (or NTVARM_PYTHON_INSTALL_DIR).
# Debian's interpreter is used, because Debian's numpy, pytest and pandas are the ones installed for it.
if(EXISTS /usr/bin/python3 AND NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
# The tests (tests/python) run the same interpreter.
set(NTVARM_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")

# The module is a shared object: the static libraries it links must be position independent.
set_target_properties(ntvarm_core ntvarm_io ntvarm_recorder ntvarm_mcap ntvarm_transport ntvarm_msgs
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(NTVARM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/ntvarm)
pybind11_add_module(_ntvarm src/module.cpp src/dynamics.cpp src/recording.cpp src/controllers.cpp)
target_link_libraries(_ntvarm PRIVATE ntvarm_core ntvarm_io ntvarm_recorder)
set_target_properties(_ntvarm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${NTVARM_PYTHON_DIR})
target_compile_definitions(_ntvarm PRIVATE NTVARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

file(GLOB NTVARM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ntvarm/*.py)
foreach(py ${NTVARM_PYTHON_SOURCES})
  get_filename_component(name ${py} NAME)
  configure_file(${py} ${NTVARM_PYTHON_DIR}/${name} COPYONLY)
endforeach()

execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_paths()['platlib'])"
                OUTPUT_VARIABLE NTVARM_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(NTVARM_PYTHON_INSTALL_DIR ${NTVARM_PYTHON_SITE} CACHE PATH "Where cmake --install puts the ntvarm package")
install(TARGETS _ntvarm LIBRARY DESTINATION ${NTVARM_PYTHON_INSTALL_DIR}/ntvarm)
install(FILES ${NTVARM_PYTHON_SOURCES} DESTINATION ${NTVARM_PYTHON_INSTALL_DIR}/ntvarm)
