# scheduler/policy: the sweep scheduler's pure parts (run progress and commits, placement), no DDS,
# no SQLite. scheduler/app: `btrl scheduler`, the DDS process and single database writer.
add_library(btrl_scheduler_policy policy/run_progress.cc policy/slot_pool.cc
  policy/lease_table.cc policy/ready_queue.cc policy/placement_policy.cc)
target_link_libraries(btrl_scheduler_policy PUBLIC btrl_common)
btrl_test(NAME scheduler_policy_test SOURCES policy/run_progress_test.cc LIBS btrl_scheduler_policy)
btrl_test(NAME scheduler_placement_test SOURCES policy/slot_pool_test.cc policy/lease_table_test.cc
  policy/ready_queue_test.cc policy/placement_policy_test.cc LIBS btrl_scheduler_policy)

# scheduler/records: the rows a sweep starts with (the scheduler's and `btrl train --db`'s).
add_library(btrl_sweep_records records/sweep_records.cc)
target_link_libraries(btrl_sweep_records PUBLIC btrl_storage btrl_config btrl_rollout btrl_common PRIVATE btrl_build_info)

add_library(btrl_scheduler app/scheduler_service.cc)
target_link_libraries(btrl_scheduler PUBLIC btrl_scheduler_policy btrl_sweep_records btrl_run_setup btrl_storage
  btrl_config btrl_dds btrl_proto btrl_common)
