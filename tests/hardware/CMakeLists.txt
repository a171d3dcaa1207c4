# End to end: a hardware worker over the robot bridge against `btrl robot-sim` (label heavy: it
# runs ~25 pivoting episodes in real time, several minutes).
if(NOT BTRL_BUILD_TESTS)
  return()
endif()
add_test(NAME hw_e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hw_e2e.sh $<TARGET_FILE:btrl>)
set_tests_properties(hw_e2e PROPERTIES LABELS "heavy" TIMEOUT 1200
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
