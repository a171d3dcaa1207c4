# Cross-process storage tests: writers killed mid-checkpoint (by a fault-injecting SQLite VFS at
# exact write offsets, and by SIGKILL at arbitrary moments) and readers racing a writer.
if(NOT BTRL_BUILD_TESTS)
  return()
endif()
find_package(SQLite3 REQUIRED)

add_library(btrl_storage_crash_testing crash_vfs.cc crash_helpers.cc)
target_link_libraries(btrl_storage_crash_testing PUBLIC btrl_storage_testing btrl_cli_light SQLite::SQLite3
  GTest::gtest)

btrl_test(NAME storage_crash_test SOURCES checkpoint_crash_test.cc LIBS btrl_storage_crash_testing
  TIMEOUT 300)
btrl_test(NAME storage_kill_test SOURCES kill_during_checkpoint_test.cc LIBS btrl_storage_crash_testing
  LABELS heavy TIMEOUT 600)
btrl_test(NAME storage_readers_test SOURCES reader_while_writing_test.cc LIBS btrl_storage_crash_testing
  TIMEOUT 300)
target_compile_definitions(storage_readers_test PRIVATE BTRL_BINARY="$<TARGET_FILE:btrl>")
add_dependencies(storage_readers_test btrl)
