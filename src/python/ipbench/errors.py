"""The exceptions of ipbench: bad input and failed commands."""


class Error(Exception):
    """Base class of ipbench's exceptions."""

    def __init__(self, message, file="", line=0, key=""):
        super().__init__(message)
        self.message = message
        #: the file the message names ("" for a --set value or none)
        self.file = file
        #: its 1-based line (0: none)
        self.line = line
        #: the dotted key, e.g. "controllers.lqr.Q" ("" when none)
        self.key = key


class ScenarioError(Error, ValueError):
    """Bad input (the CLI's exit code 2): a scenario, a --set value, a controller block, a model file.

    ``str(e)`` is the CLI's one line, "FILE:LINE: KEY: expected ..., got ..."; ``e.file``, ``e.line`` and ``e.key``
    are its parts.
    """


class RunError(Error, RuntimeError):
    """A command could not finish: an output could not be written (exit code 3), a design worker died, or a
    command reported failure. A controller whose *run* fails is not an error: its metrics say why."""
