# Cross-module, multi-process and end-to-end tests.
add_subdirectory(cli)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/storage/CMakeLists.txt)
  add_subdirectory(storage)
endif()
