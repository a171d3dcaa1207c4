# End-to-end tests of the `btrl` command as a user runs it.
if(NOT BTRL_BUILD_TESTS)
  return()
endif()
add_test(NAME cli_e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_e2e.sh $<TARGET_FILE:btrl>)
set_tests_properties(cli_e2e PROPERTIES LABELS "unit;smoke" TIMEOUT 300
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
add_test(NAME cli_learning COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_learning.sh $<TARGET_FILE:btrl>)
set_tests_properties(cli_learning PROPERTIES LABELS "heavy" TIMEOUT 600
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
add_test(NAME cli_resume_e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_e2e.sh $<TARGET_FILE:btrl>)
set_tests_properties(cli_resume_e2e PROPERTIES LABELS "unit;smoke" TIMEOUT 900
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
add_test(NAME cli_report_e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_e2e.sh $<TARGET_FILE:btrl>)
set_tests_properties(cli_report_e2e PROPERTIES LABELS "unit" TIMEOUT 300
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
