# btrl_worker_app: the `btrl worker` process (episodes over DDS). No LibTorch: actions come from
# the learner.
add_library(btrl_worker_app worker_service.cc hardware_session.cc)
target_link_libraries(btrl_worker_app PUBLIC btrl_run_setup btrl_sim btrl_rollout btrl_robot_dds btrl_dds btrl_common)
