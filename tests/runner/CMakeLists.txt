# A real training run killed inside a checkpoint write (crash VFS from tests/storage), resumed.
if(NOT BTRL_BUILD_TESTS)
  return()
endif()
btrl_test(NAME runner_crash_test SOURCES ${PROJECT_SOURCE_DIR}/services/runner/runner_test_main.cc run_crash_test.cc OWN_MAIN
  LIBS btrl_runner btrl_storage_crash_testing TIMEOUT 300)
