"""The one exception type the CLI turns into a one-line error (exit code 2)."""


class DexploreError(ValueError):
    """Invalid input: a bad config, map file, parameter or command line.

    The message names the problem and, where there is one, the fix.
    """
