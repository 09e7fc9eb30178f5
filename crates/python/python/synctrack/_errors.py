"""The exceptions of synctrack. Each carries ``path`` (the JSON path of the bad field, when
known) and ``reason``; ``str(error)`` is the whole message, as the CLI prints it."""

from typing import Optional


class _SynctrackInputError(ValueError):
    def __init__(self, message: str, path: Optional[str] = None, reason: Optional[str] = None):
        super().__init__(message)
        self.path = path
        self.reason = reason


class ScenarioError(_SynctrackInputError):
    """A scenario that cannot be parsed or fails validation (the CLI's exit code 2).

    ``path`` is the JSON path of the offending field (``controller.k``; ``.`` for the
    whole document) and ``reason`` why it is rejected; both are in the message."""


class GraphError(_SynctrackInputError):
    """A graph file or object that is not a valid graph (the CLI's exit code 2).

    ``path`` is the field inside the graph object (``edges[3].weight``), or None."""


class SweepError(_SynctrackInputError):
    """A sweep file that is invalid, an invalid scenario in it, or an output folder that holds
    another sweep (the CLI's exit code 2)."""
