# btrl_test(NAME name SOURCES a.cc ... LIBS lib ... [LABELS unit|heavy|fuzz ...] [TIMEOUT s]
#           [OWN_MAIN])
# Adds one GoogleTest executable registered with ctest as a single test (so labels and timeouts
# apply to the whole binary). Default label: unit. OWN_MAIN: the sources define main().
function(btrl_test)
  cmake_parse_arguments(T "OWN_MAIN" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT BTRL_BUILD_TESTS)
    return()
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock)
  if(NOT T_OWN_MAIN)
    target_link_libraries(${T_NAME} PRIVATE GTest::gtest_main)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1;BTRL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
