# ntvarm_transport: a thin RAII C++ layer over the Cyclone DDS C API (participants, topics, writers, readers,
# waitsets, QoS, loopback configuration, Eigen <-> sequence conversions, CDR (de)serialization).
find_package(CycloneDDS REQUIRED)

file(GLOB NTVARM_TRANSPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ntvarm_transport STATIC ${NTVARM_TRANSPORT_SOURCES})
target_include_directories(ntvarm_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The generated message types (and so the DDS headers they include) are part of the public interface.
target_link_libraries(ntvarm_transport PUBLIC ntvarm_msgs Eigen3::Eigen PRIVATE CycloneDDS::ddsc)
set_target_properties(ntvarm_transport PROPERTIES POSITION_INDEPENDENT_CODE ON)
