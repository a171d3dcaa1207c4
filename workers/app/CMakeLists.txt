# btrl_worker_app: the `btrl worker` process (episodes over DDS). No LibTorch: actions come from
# the learner.
add_library(btrl_worker_app worker_service.cc)
target_link_libraries(btrl_worker_app PUBLIC btrl_run_setup btrl_sim btrl_rollout btrl_dds btrl_common)
