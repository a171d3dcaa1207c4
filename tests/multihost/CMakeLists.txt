# Several hosts on one machine: network namespaces joined by veth links, discovery through a
# Fast DDS discovery server, UDPv4 only (DDS domains 59..79). Needs root (ip netns); skips
# (exit 77) where namespaces are not permitted.
if(NOT BTRL_BUILD_TESTS)
  return()
endif()
add_test(NAME netns_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_sweep.sh $<TARGET_FILE:btrl>)
set_tests_properties(netns_sweep PROPERTIES LABELS "heavy" TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
# The same sweep with DDS-Security on and multicast off, discovering by unicast peers
# (BTRL_DDS_PEERS); DDS domains 72..79.
add_test(NAME netns_sweep_secure COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_sweep.sh $<TARGET_FILE:btrl> --secure)
set_tests_properties(netns_sweep_secure PROPERTIES LABELS "heavy" TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
# The learner's host loses its link mid-sweep instead of a worker's; DDS domains 59..64.
add_test(NAME netns_sweep_learner_cut COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_sweep.sh $<TARGET_FILE:btrl> --learner-cut)
set_tests_properties(netns_sweep_learner_cut PROPERTIES LABELS "heavy" TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
