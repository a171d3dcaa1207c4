# Cross-module, multi-process and end-to-end tests.
add_subdirectory(cli)
add_subdirectory(storage)
add_subdirectory(runner)
add_subdirectory(service)
add_subdirectory(security)
add_subdirectory(slurm)
add_subdirectory(multihost)
add_subdirectory(hardware)
