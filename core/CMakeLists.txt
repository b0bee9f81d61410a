# ntvarm_core: the pure library (model, dynamics, control, estimation, trajectory, MRAC). No I/O, no DDS, no
# Bullet. Every .cpp under src/ belongs to it.
file(GLOB_RECURSE NTVARM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# core_controllers() registers every NTVARM_REGISTER_CONTROLLER(name) of src/control: collect the names into a
# generated list, so a new controller's source registers it without editing any list (a new file re-runs this
# through the CONFIGURE_DEPENDS glob above).
set(NTVARM_CONTROLLER_LIST "")
foreach(source ${NTVARM_CORE_SOURCES})
  if(source MATCHES "/src/control/")
    file(STRINGS ${source} registrations REGEX "^NTVARM_REGISTER_CONTROLLER\\(([a-z0-9_]+)\\)")
    foreach(line ${registrations})
      string(REGEX REPLACE "^NTVARM_REGISTER_CONTROLLER\\(([a-z0-9_]+)\\).*" "\\1" name "${line}")
      string(APPEND NTVARM_CONTROLLER_LIST "NTVARM_CONTROLLER(${name})\n")
    endforeach()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${source})
  endif()
endforeach()
set(NTVARM_CONTROLLER_INC ${CMAKE_CURRENT_BINARY_DIR}/generated/ntvarm/control/registered_controllers.inc)
file(CONFIGURE OUTPUT ${NTVARM_CONTROLLER_INC} CONTENT "${NTVARM_CONTROLLER_LIST}")

add_library(ntvarm_core STATIC ${NTVARM_CORE_SOURCES})
target_include_directories(ntvarm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ntvarm_core PUBLIC Eigen3::Eigen)
set_target_properties(ntvarm_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
