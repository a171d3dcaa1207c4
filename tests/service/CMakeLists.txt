# End-to-end tests of the sweep service (btrl up, sweep launch, faults).
if(NOT BTRL_BUILD_TESTS)
  return()
endif()
add_test(NAME service_e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/service_e2e.sh $<TARGET_FILE:btrl>)
set_tests_properties(service_e2e PROPERTIES LABELS "smoke" TIMEOUT 1200
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")

# dds_peer: generated from idl/dds/btrl.idl by fastddsgen into this directory and linked with Fast
# DDS only (no btrl library), as an outside tool would be.
set(PEER_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${PEER_GEN})
add_custom_command(
  OUTPUT ${PEER_GEN}/btrl.cxx ${PEER_GEN}/btrlPubSubTypes.cxx ${PEER_GEN}/btrl.h ${PEER_GEN}/btrlPubSubTypes.h
  COMMAND ${FASTDDSGEN} -replace -d ${PEER_GEN} ${PROJECT_SOURCE_DIR}/idl/dds/btrl.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/dds/btrl.idl
  COMMENT "fastddsgen idl/dds/btrl.idl for the independent test peer"
  VERBATIM)
add_executable(dds_peer dds_peer.cc ${PEER_GEN}/btrl.cxx ${PEER_GEN}/btrlPubSubTypes.cxx)
target_include_directories(dds_peer PRIVATE ${PEER_GEN})
target_link_libraries(dds_peer PRIVATE fastrtps fastcdr)
target_compile_options(dds_peer PRIVATE -w)
add_test(NAME service_peers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/peers_e2e.sh $<TARGET_FILE:btrl> $<TARGET_FILE:dds_peer>)
set_tests_properties(service_peers PROPERTIES LABELS "smoke" TIMEOUT 600
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
