# deploy/slurm/btrl-sweep.sbatch on a private single-node Slurm cluster (slurmctld, slurmd, munge on
# localhost, started and stopped by the test): a sweep, scancel + resubmission with identical
# results, the too-few-cores error. DDS domains 80..99. Skipped (77) without the Slurm binaries.
if(NOT BTRL_BUILD_TESTS)
  return()
endif()
add_test(NAME slurm_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep.sh $<TARGET_FILE:btrl>)
set_tests_properties(slurm_sweep PROPERTIES LABELS "heavy" TIMEOUT 900 SKIP_RETURN_CODE 77
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
