# ntvarm_msgs: the C types idlc generates from ntvarm.idl, their C++ aliases/traits, and the IDL text itself
# (the recorder embeds it as an `omgidl` MCAP schema).
find_package(CycloneDDS REQUIRED)

set(NTVARM_IDL_FILES ${CMAKE_CURRENT_SOURCE_DIR}/ntvarm.idl)

# idlc_generate makes an INTERFACE library whose generated .c sources compile into every consumer; wrapping it
# in one static library compiles them once, so several libraries can link the messages without duplicates.
idlc_generate(TARGET ntvarm_msgs_idlc FILES ${NTVARM_IDL_FILES} DEFAULT_EXTENSIBILITY final)

# The IDL text as a C++ raw string; re-run CMake (automatic: CMAKE_CONFIGURE_DEPENDS) when the .idl changes.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${NTVARM_IDL_FILES})
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/ntvarm.idl NTVARM_IDL_TEXT)
if(NTVARM_IDL_TEXT MATCHES "\\)ntvarm_idl\"")
  message(FATAL_ERROR "ntvarm.idl contains the raw-string terminator )ntvarm_idl\"")
endif()
configure_file(src/idl_text_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_text_data.cpp @ONLY)

add_library(ntvarm_msgs STATIC src/idl_text.cpp ${CMAKE_CURRENT_BINARY_DIR}/idl_text_data.cpp)
target_link_libraries(ntvarm_msgs PRIVATE ntvarm_msgs_idlc PUBLIC CycloneDDS::ddsc)
target_include_directories(ntvarm_msgs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(ntvarm_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
