"""One module per CLI subcommand; see :mod:`fuzzynsb.cli`."""
