# The `btrl` command line, in two binaries so that database and service commands never load
# LibTorch: `btrl` (everything but training) and `btrl-ml` (train, bench, learner), which btrl execs.
add_library(btrl_cli_light common.cc flags.cc query_command.cc db_command.cc config_command.cc
  rollout_command.cc sweep_command.cc scheduler_command.cc worker_command.cc up_command.cc report_command.cc bench_dds_command.cc
  export_command.cc pki_command.cc robot_sim_command.cc hw_command.cc)
target_link_libraries(btrl_cli_light PUBLIC btrl_scheduler btrl_worker_app btrl_robot_sim btrl_run_setup btrl_sim btrl_storage
  btrl_config btrl_report btrl_dds btrl_dds_security btrl_pki btrl_common)

add_library(btrl_cli_ml train_command.cc bench_command.cc learner_command.cc)
target_link_libraries(btrl_cli_ml PUBLIC btrl_cli_light btrl_sweep_records btrl_learner btrl_runner btrl_train btrl_rl_reference btrl_rl)

add_executable(btrl main.cc)
target_link_libraries(btrl PRIVATE btrl_cli_light)
add_executable(btrl-ml main_ml.cc)
target_link_libraries(btrl-ml PRIVATE btrl_cli_ml)
# `btrl` runs `btrl-ml` for the training commands: build them together.
add_dependencies(btrl btrl-ml)

btrl_test(NAME cli_flags_test SOURCES flags_test.cc LIBS btrl_cli_light)
btrl_test(NAME cli_results_db_test SOURCES query_command_test.cc db_command_test.cc
  LIBS btrl_cli_light btrl_storage_testing)
