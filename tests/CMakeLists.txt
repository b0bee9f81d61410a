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
# NTVARM_TEST_ONLY (a ;-list of area folder names) restricts the build to some areas while working on them.
set(NTVARM_TEST_ONLY "" CACHE STRING "Only build these test areas (empty: all)")
foreach(area ${NTVARM_TEST_AREAS})
  get_filename_component(area_name ${area} NAME)
  if(NTVARM_TEST_ONLY AND NOT area_name IN_LIST NTVARM_TEST_ONLY)
    continue()
  endif()
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
