# btrl_rl: SAC (explicit-gradient learner + autograd reference), Adam, replay buffer. LibTorch only;
# no transport, no storage.


add_library(btrl_rl kernels.cc mlp.cc adam.cc replay_buffer.cc sac_learner.cc sac_policy.cc math_setup.cc
  rate_limiter.cc replay_table.cc)
target_link_libraries(btrl_rl PUBLIC btrl_common ${TORCH_LIBRARIES})
# Identical rounding in every target_clones variant (see kernels.h).
set_source_files_properties(kernels.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")

# The autograd reference is only for tests and the benchmark; kept apart so the product's code does
# not pull torch/torch.h into its compile.
add_library(btrl_rl_reference sac_autograd.cc)
target_link_libraries(btrl_rl_reference PUBLIC btrl_rl)

btrl_test(NAME rl_test
  SOURCES rl_test_main.cc mlp_test.cc adam_test.cc squashed_gaussian_test.cc replay_buffer_test.cc
          sac_learner_test.cc replay_table_test.cc
  LIBS btrl_rl btrl_rl_reference OWN_MAIN)
