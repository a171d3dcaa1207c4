# btrl_robot: the transport-free robot interface BT nodes use (pose and wrench in, Cartesian goal
# and stiffness out), the safety limits that wrap any implementation, and BridgeRobot (a robot on
# the far side of a message bridge, without the transport). No DDS, no simulator.
add_library(btrl_robot safe_robot.cc bridge_robot.cc)
target_link_libraries(btrl_robot PUBLIC btrl_common)

# btrl_robot_dds: the robot bridge over DDS (idl/dds/robot_bridge.idl, docs/robot-bridge.md).
add_library(btrl_robot_dds dds_bridge.cc)
target_link_libraries(btrl_robot_dds PUBLIC btrl_robot btrl_dds btrl_robot_bridge_types)

btrl_test(NAME robot_test SOURCES safe_robot_test.cc bridge_robot_test.cc LIBS btrl_robot)
