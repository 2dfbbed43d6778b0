"""A trial's recorded path as plain arrays: what the per-trial metrics read.

A trial set is one long frame (:func:`mcng.experiment.trials.run_trial_set`); the metrics of its
thousands of trials take their columns from that frame once and slice them per trial, rather
than selecting a small pandas frame per trial (which cost far more than the metrics).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # frames are read through their columns: the trials stage imports no pandas
    import pandas as pd

# The columns of a trial record that hold the step's sensory values: sensor_0 ... sensor_{F-1}
# (here, not in mcng.experiment.trials, so that the intermediate files' layouts can name them
# without importing the trial loop: the stages that read no trial would rerun on its edits).
SENSORY_PREFIX = "sensor_"
# The columns a path holds; reward and goal_reached may be absent (a hand-made trial).
_COLUMNS = {"step": np.int64, "x": float, "y": float, "heading": float, "command": float,
            "assembly": np.int64, "reward": float, "collision": bool, "goal_reached": bool}


@dataclass(frozen=True)
class TrialPath:
    """One trial, row ``k`` the node activated at step ``k`` (see :mod:`mcng.experiment.trials`).

    ``command`` is float with NaN for the start row (no command); ``reward`` and
    ``goal_reached`` are None when the frame it came from had no such column.
    """

    step: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    command: np.ndarray
    assembly: np.ndarray
    collision: np.ndarray
    reward: np.ndarray | None = None
    goal_reached: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.step.size)

    @property
    def xy(self) -> np.ndarray:
        """Positions, shape (rows, 2)."""
        return np.column_stack((self.x, self.y))

    @classmethod
    def from_frame(cls, frame: pd.DataFrame) -> TrialPath:
        """The path of one trial's frame (rows in step order)."""
        return cls(**_columns(frame, slice(None)))


def as_path(trial: TrialPath | pd.DataFrame) -> TrialPath:
    """``trial`` as a :class:`TrialPath` (a frame is converted, a path returned as it is)."""
    return trial if isinstance(trial, TrialPath) else TrialPath.from_frame(trial)


def split_trials(trials: pd.DataFrame, keys: Sequence[str]
                 ) -> Iterator[tuple[tuple[Any, ...], TrialPath]]:
    """Every trial of a long frame, keyed by ``keys``, in the order ``groupby(sort=False)``
    gives (first appearance), each path in step order."""
    group = trials.groupby(list(keys), sort=False).ngroup().to_numpy()
    order = np.lexsort((trials["step"].to_numpy(), group))
    ordered = trials.iloc[order]
    bounds = np.flatnonzero(np.diff(group[order])) + 1
    starts = np.r_[0, bounds]
    stops = np.r_[bounds, len(ordered)]
    columns = _columns(ordered, slice(None))
    key_values = [ordered[key].to_numpy() for key in keys]
    for start, stop in zip(starts, stops, strict=True):
        rows = slice(int(start), int(stop))
        path = TrialPath(**{name: None if values is None else values[rows]
                            for name, values in columns.items()})
        yield tuple(values[start] for values in key_values), path


def _columns(frame: pd.DataFrame, rows: slice) -> dict[str, np.ndarray | None]:
    out: dict[str, np.ndarray | None] = {}
    for name, dtype in _COLUMNS.items():
        if name not in frame.columns:
            if name in ("reward", "goal_reached"):
                out[name] = None
                continue
            raise KeyError(f"a trial frame needs the column {name!r}")
        column = frame[name]
        if name == "command":
            out[name] = column.to_numpy(dtype=float, na_value=np.nan)[rows]
        else:
            out[name] = column.to_numpy(dtype=dtype)[rows]
    return out
