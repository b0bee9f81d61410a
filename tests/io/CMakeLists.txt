# The URDF loader under libFuzzer (label "fuzz"): 20 s from the test robots (robots/test/, panda.urdf).
include(${CMAKE_SOURCE_DIR}/tests/support/libfuzzer.cmake)
file(GLOB urdf_fuzz_core CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/src/model/*.cpp
     ${CMAKE_SOURCE_DIR}/core/src/dynamics/*.cpp)
set(urdf_fuzz_seeds ${CMAKE_CURRENT_BINARY_DIR}/urdf_fuzz_seeds)
file(GLOB urdf_fuzz_seed_files ${CMAKE_SOURCE_DIR}/robots/test/*.urdf ${CMAKE_SOURCE_DIR}/robots/*.urdf)
file(COPY ${urdf_fuzz_seed_files} DESTINATION ${urdf_fuzz_seeds})
ntvarm_add_libfuzzer_test(urdf_loader_fuzz fuzz
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/urdf_loader_fuzz.cpp ${CMAKE_SOURCE_DIR}/io/src/urdf.cpp ${urdf_fuzz_core}
  INCLUDES ${CMAKE_SOURCE_DIR}/core/include ${CMAKE_SOURCE_DIR}/io/include ${EIGEN3_INCLUDE_DIRS}
           ${CMAKE_SOURCE_DIR}/core/src/dynamics
  LINK -lurdfdom_model -lconsole_bridge
  CORPUS ${urdf_fuzz_seeds}
  SECONDS 20
  LSAN_SUPPRESSIONS ${CMAKE_CURRENT_SOURCE_DIR}/urdfdom.lsan)
