# btrl_bt: the Behavior Tree engine. Parses BehaviorTree.CPP v4 XML into an immutable Tree and
# ticks per-episode TreeInstances. Depends on btrl_common; tinyxml2 is an implementation detail.
find_package(tinyxml2 REQUIRED)

set(BTRL_BT_SOURCES
  blackboard.cc
  btlog_logger.cc
  export.cc
  factory.cc
  hooks.cc
  node_init.cc
  node_status.cc
  parameter_space.cc
  port.cc
  text_logger.cc
  tree.cc
  tree_instance.cc
  internal/builtin_nodes.cc
  internal/control_nodes.cc
  internal/decorator_nodes.cc
  internal/executor.cc
  internal/port_binder.cc
  internal/script.cc
  internal/script_nodes.cc
  internal/tree_compiler.cc
  internal/tree_compiler_scripts.cc
)

add_library(btrl_bt ${BTRL_BT_SOURCES})
target_include_directories(btrl_bt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(btrl_bt PUBLIC btrl_common PRIVATE tinyxml2::tinyxml2)

# Throughput benchmark (not a test): `taskset -c 0 bt_bench`.
add_executable(bt_bench bt_bench.cc)
target_link_libraries(bt_bench PRIVATE btrl_bt)

if(BTRL_BUILD_TESTS)
  # Test doubles shared by the bt tests (scripted leaves, task-node stand-ins).
  add_library(btrl_bt_testing testing/fake_nodes.cc testing/extension_fakes.cc)
  target_link_libraries(btrl_bt_testing PUBLIC btrl_bt)

  btrl_test(NAME bt_test
    SOURCES
      blackboard_test.cc
      conditions_test.cc
      control_nodes_test.cc
      corpus_test.cc
      custom_ports_test.cc
      decorator_nodes_test.cc
      deploy_trees_test.cc
      documents_test.cc
      export_test.cc
      factory_test.cc
      hooks_test.cc
      loggers_test.cc
      parent_node_test.cc
      port_test.cc
      script_test.cc
      tick_allocation_test.cc
      tree_compiler_test.cc
      tree_instance_test.cc
      v4_nodes_test.cc
    LIBS btrl_bt_testing btrl_bt tinyxml2::tinyxml2
    LABELS unit)
  # Where deploy/trees is when the test runs outside ctest (ctest sets BTRL_SOURCE_DIR).
  target_compile_definitions(bt_test PRIVATE BTRL_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")

  # The parser fuzz test compiles the engine a second time, with ASan and UBSan.
  list(TRANSFORM BTRL_BT_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  btrl_test(NAME bt_fuzz_test
    SOURCES xml_fuzz_test.cc script_fuzz_test.cc testing/fake_nodes.cc testing/extension_fakes.cc
            ${BTRL_BT_SOURCES}
    LIBS btrl_common tinyxml2::tinyxml2
    LABELS fuzz
    TIMEOUT 120)
  if(TARGET bt_fuzz_test)
    set(BTRL_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all
        -fno-omit-frame-pointer)
    # GCC 12 reports false -Wmaybe-uninitialized inside std::variant under the sanitizers.
    target_compile_options(bt_fuzz_test PRIVATE ${BTRL_SANITIZE} -Wno-maybe-uninitialized)
    target_link_options(bt_fuzz_test PRIVATE ${BTRL_SANITIZE})
    target_compile_definitions(bt_fuzz_test PRIVATE
      BTRL_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
  endif()
endif()
