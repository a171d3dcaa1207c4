# btrl_rollout: runs a BT episode against an EpisodeWorld and forms upper-level transitions. No
# simulator, no learner: worlds and policies plug in through interfaces.
add_library(btrl_rollout episode_runner.cc upper_level.cc task.cc method.cc run_plan.cc evaluation.cc)
target_link_libraries(btrl_rollout PUBLIC btrl_bt btrl_tasks btrl_common)
