# The `btrl` command line.
add_library(btrl_cli flags.cc train_command.cc rollout_command.cc bench_command.cc
  query_command.cc db_command.cc config_command.cc export_command.cc)
target_link_libraries(btrl_cli PUBLIC btrl_runner btrl_train btrl_sim btrl_rl_reference btrl_rl btrl_common
  btrl_storage btrl_config)

add_executable(btrl main.cc)
target_link_libraries(btrl PRIVATE btrl_cli)

btrl_test(NAME cli_flags_test SOURCES flags_test.cc LIBS btrl_cli)
btrl_test(NAME cli_results_db_test SOURCES query_command_test.cc db_command_test.cc
  LIBS btrl_cli btrl_storage_testing)
