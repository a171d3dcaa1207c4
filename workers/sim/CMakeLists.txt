# btrl_sim: simulated worlds (Bullet) and their BT nodes, and the task registry.
find_package(PkgConfig REQUIRED)
# Double-precision Bullet: distances near the 0.01 m contact threshold must not depend on float
# rounding.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

include(${PROJECT_SOURCE_DIR}/cmake/embed_trees.cmake)
btrl_embed_trees(OUT ${CMAKE_CURRENT_BINARY_DIR}/builtin_trees.cc DIR ${PROJECT_SOURCE_DIR}/deploy/trees)

add_library(btrl_sim
  obstacle_scene.cc
  obstacle2d_world.cc
  obstacle2d_nodes.cc
  flat_obstacle2d_env.cc
  pivoting_scene.cc
  pivoting_world.cc
  pivoting_nodes.cc
  task.cc
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_trees.cc)
target_link_libraries(btrl_sim PUBLIC btrl_rollout btrl_robot btrl_bt btrl_tasks btrl_common PRIVATE PkgConfig::BULLET)

btrl_test(NAME sim_test
  SOURCES obstacle_scene_test.cc obstacle2d_episode_test.cc flat_obstacle2d_env_test.cc
          builtin_trees_test.cc
  LIBS btrl_sim tinyxml2::tinyxml2)

btrl_test(NAME pivoting_test SOURCES pivoting_test.cc LIBS btrl_sim TIMEOUT 120)

# Real-time factor of the pivoting scene at 1 kHz and the wall cost of one episode.
add_executable(pivoting_bench pivoting_bench.cc)
target_link_libraries(pivoting_bench PRIVATE btrl_sim)

# btrl_robot_sim: `btrl robot-sim`, the pivoting scene in real time behind the robot bridge.
add_library(btrl_robot_sim robot_sim.cc)
target_link_libraries(btrl_robot_sim PUBLIC btrl_sim btrl_robot_dds btrl_dds)
# The bridge over DDS against RobotSim in-process (domain 213, shared memory; ~2 s).
btrl_test(NAME robot_sim_test SOURCES robot_sim_test.cc LIBS btrl_robot_sim TIMEOUT 60)
