"""Subcommands of the dexplore CLI, one module each."""
