# btrl_runner: runs a training cell against the results database (checkpoints, resume, episode
# log, final evaluation). The adapter between services/train and storage/.
add_library(btrl_runner recorded_run.cc)
target_link_libraries(btrl_runner PUBLIC btrl_train btrl_storage btrl_config btrl_proto btrl_common)

btrl_test(NAME runner_test SOURCES runner_test_main.cc recorded_run_test.cc LIBS btrl_runner OWN_MAIN)
