# Services: long-running processes and the command line. train/ is the single-process training
# loop (no transport); cli/ is the `btrl` command.
add_subdirectory(config)
add_subdirectory(train)
add_subdirectory(runner)
add_subdirectory(report)
add_subdirectory(cli)
