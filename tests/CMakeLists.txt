find_package(GTest REQUIRED)
include(GoogleTest)

# ntvarm_add_test(NAME LABEL SOURCES... [LIBS libs...]): one gtest executable registered with CTest.
function(ntvarm_add_test name label)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} TIMEOUT ${ARG_TIMEOUT}
                       DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

file(GLOB NTVARM_TEST_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${NTVARM_TEST_AREAS})
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
