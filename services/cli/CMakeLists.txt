# btrl command line: filled in with the CLI.
