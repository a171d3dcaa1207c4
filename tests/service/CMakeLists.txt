# End-to-end tests of the sweep service (btrl up, sweep launch, faults).
if(NOT BTRL_BUILD_TESTS)
  return()
endif()
add_test(NAME service_e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/service_e2e.sh $<TARGET_FILE:btrl>)
set_tests_properties(service_e2e PROPERTIES LABELS "smoke" TIMEOUT 1200
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
