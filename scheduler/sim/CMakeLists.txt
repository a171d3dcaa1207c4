# scheduler/sim: a discrete-event simulation of a sweep on a cluster driving the real placement
# policy (btrl_scheduler_policy); no DDS, no SQLite. btrl-placement-sim prints its figures.
add_library(btrl_placement_sim cluster_sim.cc service_loop_cost.cc)
target_link_libraries(btrl_placement_sim PUBLIC btrl_scheduler_policy btrl_common)

add_executable(btrl-placement-sim main.cc)
target_link_libraries(btrl-placement-sim PRIVATE btrl_placement_sim)

btrl_test(NAME placement_sim_test SOURCES placement_sim_test.cc LIBS btrl_placement_sim TIMEOUT 60)
