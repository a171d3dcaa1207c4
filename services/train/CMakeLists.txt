# btrl_run_setup: what a run is (options, their sweep-config form and fingerprint) and what follows
# from it before learning (task, method, contexts, seeds, dimensions), plus learning-curve
# analysis. No LibTorch: the scheduler and workers link this, not btrl_train.
add_library(btrl_run_setup run_setup.cc run_options.cc learning_curve.cc)
target_link_libraries(btrl_run_setup PUBLIC btrl_sim btrl_rollout btrl_tasks btrl_config btrl_proto btrl_common)

# btrl_train: one run of a method on a task in one process (actor + learner + evaluator), no
# transport. Learners: RunLearner (SAC) and BoLearner (BT-BO) behind one interface (learner.h);
# the learner service reuses them.
add_library(btrl_train learner.cc learner_state.cc run_learner.cc bo_learner.cc trainer.cc trainer_checkpoint.cc)
target_link_libraries(btrl_train PUBLIC btrl_run_setup btrl_rl btrl_bo btrl_proto btrl_common)

btrl_test(NAME train_test SOURCES train_test_main.cc learning_curve_test.cc trainer_test.cc
  trainer_checkpoint_test.cc bo_learner_test.cc
  LIBS btrl_train OWN_MAIN)
