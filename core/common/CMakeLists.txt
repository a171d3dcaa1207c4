# btrl_common: Status, logging, seeded random streams, clocks. Depends on nothing.
add_library(btrl_common status.cc logging.cc random.cc commit_stamp.cc)
target_include_directories(btrl_common PUBLIC ${PROJECT_SOURCE_DIR})

btrl_test(NAME common_test SOURCES status_test.cc random_test.cc commit_stamp_test.cc LIBS btrl_common)

# btrl_build_info: BuildCommit(), regenerated at every build (cmake/build_commit.cmake).
set(BTRL_BUILD_COMMIT_CC ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc)
add_custom_target(btrl_build_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${BTRL_BUILD_COMMIT_CC}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${BTRL_BUILD_COMMIT_CC}
  COMMENT "" VERBATIM)
add_library(btrl_build_info ${BTRL_BUILD_COMMIT_CC})
add_dependencies(btrl_build_info btrl_build_commit)
target_include_directories(btrl_build_info PUBLIC ${PROJECT_SOURCE_DIR})
