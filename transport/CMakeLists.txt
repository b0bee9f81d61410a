# ntvarm_transport: a thin RAII C++ layer over the Cyclone DDS C API (participants, topics, writers, readers,
# waitsets, QoS, loopback configuration, Eigen <-> sequence conversions, CDR (de)serialization).
find_package(CycloneDDS REQUIRED)
find_package(nlohmann_json REQUIRED)

file(GLOB NTVARM_TRANSPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ntvarm_transport STATIC ${NTVARM_TRANSPORT_SOURCES})
target_include_directories(ntvarm_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The generated message types (and so the DDS headers they include) are part of the public interface.
target_link_libraries(ntvarm_transport PUBLIC ntvarm_msgs Eigen3::Eigen PRIVATE CycloneDDS::ddsc nlohmann_json::nlohmann_json)
set_target_properties(ntvarm_transport PROPERTIES POSITION_INDEPENDENT_CODE ON)

# DDS Security: the plugins ship with Cyclone (Debian keeps them in a private folder of the library); their
# folder is compiled in, NTVARM_DDS_SECURITY_PLUGIN_DIR overrides it at run time.
find_library(NTVARM_DDS_SECURITY_AUTH_LIB NAMES dds_security_auth
             PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
             NO_DEFAULT_PATH)
if(NTVARM_DDS_SECURITY_AUTH_LIB)
  get_filename_component(NTVARM_DDS_SECURITY_PLUGIN_DIR ${NTVARM_DDS_SECURITY_AUTH_LIB} DIRECTORY)
  target_compile_definitions(ntvarm_transport PRIVATE
                             NTVARM_DDS_SECURITY_PLUGIN_DIR="${NTVARM_DDS_SECURITY_PLUGIN_DIR}")
else()
  message(STATUS "DDS Security plugins not found: secured participants need NTVARM_DDS_SECURITY_PLUGIN_DIR")
endif()
