"""Subcommands of the kindsl command line, one module each."""
