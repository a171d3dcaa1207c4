# btrl_common: Status, logging, seeded random streams, clocks. Depends on nothing.
add_library(btrl_common status.cc logging.cc random.cc)
target_include_directories(btrl_common PUBLIC ${PROJECT_SOURCE_DIR})

btrl_test(NAME common_test SOURCES status_test.cc random_test.cc LIBS btrl_common)
