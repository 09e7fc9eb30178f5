"""synctrack: synchronized tracking control of multi-agent systems, from Python.

The native module wraps the Rust library crates directly (no subprocess, no CSV)::

    import synctrack
    result = synctrack.run("scenarios/paper.json")
    result.summary["tracking"]["max_abs_error"]
    result.trace["y_1"]            # a 1-D float64 numpy array
    df = result.to_pandas()        # needs pandas (not a dependency)

Runs release the GIL; Ctrl-C (KeyboardInterrupt) stops a long run or sweep cleanly within a
sample. See docs/python.md for a walk-through.
"""

from __future__ import annotations

import json
import os
import sys
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _native
from ._errors import GraphError, ScenarioError, SweepError

__all__ = [
    "run",
    "graph_check",
    "schema",
    "sweep",
    "RunResult",
    "ScenarioError",
    "GraphError",
    "SweepError",
]

Source = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _source(value: Source, what: str) -> Tuple[str, str, bool]:
    """(text or path, origin for messages, is_path) of a path, a JSON string or a dict."""
    if isinstance(value, Mapping):
        try:
            return json.dumps(value, allow_nan=False), f"<{what} dict>", False
        except (TypeError, ValueError) as e:
            raise TypeError(f"{what}: the dict is not JSON-serialisable: {e}") from None
    if isinstance(value, os.PathLike):
        path = os.fspath(value)
        return path, path, True
    if isinstance(value, str):
        if value.lstrip().startswith("{"):
            return value, f"<{what} string>", False
        return value, value, True
    raise TypeError(f"{what}: expected a path, a JSON string or a dict, got {type(value).__name__}")


class RunResult:
    """The outcome of :func:`run`.

    Attributes:
        summary: summary.json as a dict (the same dict ``json.load`` gives for the file the
            CLI writes).
        trace: the trace.csv columns, in file order, as 1-D float64 numpy arrays keyed by the
            column names (``t``, ``y_d``, ``y_1``, ``u_1``, ``s_1``, ``theta_norm_1``, …).
        warnings: what ``synctrack run`` prints as warnings.
        error: for a run that diverged, where and why (its trace and summary stop there);
            else None. ``summary["status"]`` says the same.
    """

    __slots__ = ("summary", "trace", "warnings", "error")

    def __init__(self, summary: Dict[str, Any], trace: Dict[str, np.ndarray],
                 warnings: List[str], error: Optional[str]):
        self.summary = summary
        self.trace = trace
        self.warnings = warnings
        self.error = error

    def to_pandas(self):
        """The trace as a ``pandas.DataFrame`` (columns as in trace.csv). Needs pandas."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("RunResult.to_pandas() needs pandas: pip install pandas") from None
        return pd.DataFrame(self.trace, copy=False)

    def __repr__(self) -> str:
        rows = len(self.trace["t"]) if "t" in self.trace else 0
        return (f"RunResult(scenario={self.summary.get('scenario')!r}, status="
                f"{self.summary.get('status')!r}, rows={rows}, columns={len(self.trace)})")


def run(scenario: Source) -> RunResult:
    """Validate and run a scenario, as ``synctrack run`` does, without writing files.

    Args:
        scenario: a scenario file path, a JSON string, or a dict (the parsed file; edit it
            freely, e.g. ``s["controller"]["k"] = 5.0``).

    Returns:
        A :class:`RunResult`: ``.summary`` (summary.json as a dict), ``.trace`` (trace.csv's
        columns as float64 numpy arrays, bit for bit the numbers the CLI writes).

    Raises:
        ScenarioError: the scenario is invalid; the message names the JSON path and the reason.
        KeyboardInterrupt: Ctrl-C; the run stops within a sample.
    """
    text, origin, is_path = _source(scenario, "scenario")
    summary, columns, warnings, error = _native.run(text, origin, is_path)
    trace = {name: np.frombuffer(data, dtype=np.float64) for name, data in columns}
    return RunResult(json.loads(summary), trace, list(warnings), error)


def graph_check(graph: Source, dense_limit: int = _native.DEFAULT_DENSE_LIMIT) -> Dict[str, Any]:
    """Check a graph against Theorem 1: the dict ``synctrack graph check --json`` prints.

    Args:
        graph: a graph file path, a JSON string, or a dict (explicit edges or a generator).
        dense_limit: largest N + 1 for the dense spectral fields (as ``--dense-limit``).

    Raises:
        GraphError: the file cannot be read or is not a valid graph.
    """
    text, origin, is_path = _source(graph, "graph")
    return json.loads(_native.graph_check(text, origin, is_path, dense_limit))


def schema() -> Dict[str, Any]:
    """The JSON Schema of scenario files (what ``synctrack schema`` prints), as a dict."""
    return json.loads(_native.schema())


ProgressCallback = Callable[[int, int, int], None]


def _stderr_progress(done: int, todo: int, failed: int) -> None:
    extra = f", {failed} failed" if failed else ""
    end = "\n" if done >= todo else ""
    sys.stderr.write(f"\rsweep: {done}/{todo} runs{extra}   {end}")
    sys.stderr.flush()


def sweep(sweep: Source, out: Union[str, "os.PathLike[str]"], jobs: Optional[int] = None,
          shard: Optional[Tuple[int, int]] = None, resume: bool = False,
          progress: Union[bool, ProgressCallback] = True) -> Dict[str, Any]:
    """Run (or resume) a sweep into the folder ``out``, as ``synctrack sweep`` does: the
    same ``sweep.json`` and ``results.jsonl`` (one JSON record per run).

    Args:
        sweep: a sweep file path (its ``base`` path is relative to the file), a JSON string
            or a dict (``base`` relative to the current directory).
        out: output folder.
        jobs: worker threads (default: the number of CPUs).
        shard: ``(k, n)`` to run only shard k of n (1-based), as ``--shard k/n``.
        resume: continue the sweep in ``out``, skipping the runs already recorded.
        progress: True (default) for a line on stderr, False for none, or a callable
            ``progress(done, todo, failed)`` called from the calling thread as runs finish.

    Returns:
        A dict: ``total``, ``in_shard``, ``already_done``, ``ran``, ``failed``,
        ``lost_tracking`` and ``results`` (the path of results.jsonl). Read the records with
        ``[json.loads(line) for line in open(d["results"])]``.

    Raises:
        SweepError: invalid sweep file, invalid scenario in it, or ``out`` holds another sweep.
        KeyboardInterrupt: Ctrl-C; the runs in flight stop and are not recorded, so
            ``resume=True`` completes the sweep.
    """
    text, origin, is_path = _source(sweep, "sweep")
    if progress is True:
        callback: Optional[ProgressCallback] = _stderr_progress
    elif progress is False or progress is None:
        callback = None
    elif callable(progress):
        callback = progress
    else:
        raise TypeError("progress: expected a bool or a callable(done, todo, failed)")
    return _native.sweep(text, origin, is_path, os.fspath(out), jobs, shard, resume, callback)
