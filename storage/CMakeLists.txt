# btrl_storage: the SQLite results database — schema + migrations, the single writer
# (ResultStore), read-only readers (ResultReader), table rendering and file maintenance.
# SQLite is a private dependency: no public header includes sqlite3.h (storage/internal/ does).
find_package(SQLite3 REQUIRED)

add_library(btrl_storage
  crc32c.cc
  db_maintenance.cc
  result_reader.cc
  result_store.cc
  rows.cc
  schema.cc
  table_format.cc
  internal/backup.cc
  internal/json.cc
  internal/migrate.cc
  internal/run_queries.cc
  internal/sqlite.cc)
target_link_libraries(btrl_storage PUBLIC btrl_common PRIVATE SQLite::SQLite3)

if(BTRL_BUILD_TESTS)
  # Shared by the tests here, tests/storage and the CLI tests.
  add_library(btrl_storage_testing testing/temp_dir.cc testing/checkpoint_fixture.cc testing/capture.cc)
  target_link_libraries(btrl_storage_testing PUBLIC btrl_storage GTest::gtest)
endif()
btrl_test(NAME storage_test
  SOURCES crc32c_test.cc json_test.cc schema_test.cc result_store_test.cc result_reader_test.cc
          aggregate_views_test.cc table_format_test.cc db_maintenance_test.cc
  LIBS btrl_storage_testing SQLite::SQLite3)

add_executable(storage_bench storage_bench.cc)
target_link_libraries(storage_bench PRIVATE btrl_storage)
