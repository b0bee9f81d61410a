# ntvarm_security: the project's DDS Security files (certificate authority, identities, governance and
# permissions documents) made with OpenSSL's libcrypto; `ntv security init` is its front end.
find_package(OpenSSL REQUIRED)

file(GLOB NTVARM_SECURITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ntvarm_security STATIC ${NTVARM_SECURITY_SOURCES})
target_include_directories(ntvarm_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_security PRIVATE OpenSSL::Crypto)
set_target_properties(ntvarm_security PROPERTIES POSITION_INDEPENDENT_CODE ON)
