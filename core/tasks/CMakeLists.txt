# btrl_tasks: task rules without a simulator: context spaces + Latin hypercube, obstacle2d geometry
# and rewards, outcomes.
add_library(btrl_tasks context.cc obstacle2d_rules.cc pivoting_rules.cc outcome.cc)
target_link_libraries(btrl_tasks PUBLIC btrl_common)

btrl_test(NAME tasks_test SOURCES context_test.cc obstacle2d_rules_test.cc pivoting_rules_test.cc LIBS btrl_tasks)
