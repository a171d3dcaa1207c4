# btrl_dds: the Fast DDS adapter (participants from btrl's XML QoS profiles, typed writers and
# readers) and the generated message types. The only library that includes Fast DDS headers,
# besides the generated types.
set(BTRL_PROFILES_XML ${PROJECT_SOURCE_DIR}/deploy/dds/btrl_profiles.xml)
set(BTRL_PROFILES_H ${CMAKE_CURRENT_BINARY_DIR}/services/common/dds_profiles.h)
add_custom_command(
  OUTPUT ${BTRL_PROFILES_H}
  COMMAND ${CMAKE_COMMAND} -DIN=${BTRL_PROFILES_XML} -DOUT=${BTRL_PROFILES_H}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_profiles.cmake
  DEPENDS ${BTRL_PROFILES_XML} ${CMAKE_CURRENT_SOURCE_DIR}/embed_profiles.cmake
  COMMENT "embed deploy/dds/btrl_profiles.xml"
  VERBATIM)
add_library(btrl_dds dds.cc addressed_topics.cc local_channel.cc process.cc checkpoint_chunks.cc stale_link.cc ${BTRL_PROFILES_H})
target_include_directories(btrl_dds PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(btrl_dds PUBLIC btrl_dds_types btrl_dds_security btrl_common fastrtps fastcdr)

# btrl_dds_security: the Fast DDS DDS-Security properties for an identity of a `btrl pki` directory,
# after checking its files (dds_security.h).
add_library(btrl_dds_security dds_security.cc)
target_link_libraries(btrl_dds_security PUBLIC btrl_pki btrl_common fastrtps)

btrl_test(NAME dds_test SOURCES dds_test.cc checkpoint_chunks_test.cc stale_link_test.cc local_channel_test.cc LIBS btrl_dds TIMEOUT 120)
