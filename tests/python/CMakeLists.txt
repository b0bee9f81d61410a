# The Python package's tests, run by pytest (Debian's python3-pytest) from CTest, one entry per file.
if(NOT TARGET _ntvarm)
  return()
endif()
file(GLOB NTVARM_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${NTVARM_PYTESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python_${name}
           COMMAND ${NTVARM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
  set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;NTVARM_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()
