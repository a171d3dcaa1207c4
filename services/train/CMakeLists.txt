# btrl_train: one run of a method on a task in one process (actor loop + learner), no transport.
add_library(btrl_train learning_curve.cc trainer.cc trainer_checkpoint.cc)
target_link_libraries(btrl_train PUBLIC btrl_sim btrl_rollout btrl_rl btrl_tasks btrl_proto btrl_common)

btrl_test(NAME train_test SOURCES train_test_main.cc learning_curve_test.cc trainer_test.cc
  trainer_checkpoint_test.cc
  LIBS btrl_train OWN_MAIN)
