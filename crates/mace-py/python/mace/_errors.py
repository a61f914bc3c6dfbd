"""The exceptions of the package (raised by the engine with the command line's messages)."""


class Error(Exception):
    """A failure of the engine: a file that cannot be written, a trial that cannot go on."""


class BadInput(Error, ValueError):
    """Bad input: an unknown map or strategy, a malformed map file or config, a bad value.

    The message is the one line the ``mace`` command prints for the same input.
    """
