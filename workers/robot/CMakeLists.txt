# btrl_robot: the transport-free robot interface BT nodes use (pose and wrench in, Cartesian goal
# and stiffness out) and the safety limits that wrap any implementation. No DDS, no simulator.
add_library(btrl_robot safe_robot.cc)
target_link_libraries(btrl_robot PUBLIC btrl_common)

btrl_test(NAME robot_test SOURCES safe_robot_test.cc LIBS btrl_robot)
