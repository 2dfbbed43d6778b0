"""Declared layouts of the pipeline's intermediate files, checked whenever a stage loads one.

A stage that reads a damaged intermediate (a truncated or zero-byte archive, flipped bytes, a
missing array, an array of the wrong shape or type) must not fail with a bare ``BadZipFile``,
``zlib.error`` or ``KeyError`` — nor, worse, compute on it: a random walk whose observations
had 7 columns once gave a plausible d_GP of 3.69.  Each intermediate therefore has one
declared layout here — its arrays (or JSON keys), their dtypes and their shapes — and
:func:`load_intermediate` checks a file against it on load.  A failure raises
:class:`IntermediateError` naming the file, what is wrong and what to do: delete the file and
rerun the workflow, which recomputes it with the stage that wrote it.

Shapes are tuples of fixed sizes and symbolic names.  A name takes one value throughout a
file (``T`` is the number of transitions in every array of a random walk); ``F`` (the
sensory dimension, which the config schema fixes at 8 receptive fields) and ``A`` (the three
motor commands) are known in advance and may be overridden by the caller.
"""

from __future__ import annotations

import json
import os
import zipfile
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mcng.common.io import load_npz
from mcng.experiment.trial_path import SENSORY_PREFIX

# Sizes every pipeline intermediate shares: 8 receptive fields, 3 motor commands.
KNOWN_DIMS = {"F": 8, "A": 3}


@dataclass(frozen=True)
class Array:
    """An array of a layout: its dtype (numpy's name, e.g. ``float32``, or ``str`` for
    unicode strings of any length) and shape; a float array must hold finite values unless
    ``nan_allowed`` (NaN then marks a value that does not apply; infinities are refused
    either way)."""

    dtype: str
    shape: tuple[int | str, ...]
    nan_allowed: bool = False


@dataclass(frozen=True)
class Layout:
    """One intermediate file: what it is, which stage writes it, and its arrays or keys."""

    name: str
    stage: str
    arrays: Mapping[str, Array]


_SCALAR_F, _SCALAR_I = Array("float64", ()), Array("int64", ())
_SCALAR_F_OR_NAN = Array("float64", (), nan_allowed=True)
_ONLINE = {"situation": Array("int64", ("S",)), "command": Array("int64", ("S",)),
           "next_situation": Array("int64", ("S",)), "reward": Array("float64", ("S",)),
           "collision": Array("bool", ("S",)), "goal_reached": Array("bool", ("S",)),
           "episode_end": Array("bool", ("S",)), "pose": Array("float64", ("S", 3))}

RANDOM_WALK = Layout("random walk", "collect", {
    "observations": Array("float32", ("T", "F")),
    "next_observations": Array("float32", ("T", "F")),
    "actions": Array("int8", ("T",)),
    "collisions": Array("bool", ("T",)),
    "poses": Array("float64", ("T", 3)),
    "next_poses": Array("float64", ("T", 3)),
})
GAS = Layout("trained gas", "train_gas", {
    "prototypes": Array("float64", ("N", "F")),
    "winner_counts": Array("int64", ("N",)),
    "entropy_trace": Array("float64", ("K", 2)),
    # d_eff is NaN on a plain net, eps0_scale off the literal rule (neither applies there).
    "m": _SCALAR_F, "d_eff": _SCALAR_F_OR_NAN, "n_units": _SCALAR_I, "steps": _SCALAR_I,
    "lambda_final": _SCALAR_F, "capped_fraction": _SCALAR_F, "rate_ratio": _SCALAR_F,
    "eps0_scale": _SCALAR_F_OR_NAN,
})
SENSORIMOTOR = Layout("sensorimotor architecture", "train_sensorimotor", {
    "competence": Array("float64", ("N", "A", "N")),
    "evaluation": Array("float64", ("N", "A", "N")),
    "termination": Array("float64", ("N", "A", "N")),
    "transition_counts": Array("int64", ("N", "A", "N")),
    "visits": Array("int64", ("N", "A")),
    "discount": _SCALAR_F, "untried_value": _SCALAR_F, "eta_min": _SCALAR_F,
    **{f"online_{key}": array for key, array in _ONLINE.items()},
})
# An acting net's map and weights at each checkpoint of its life (mcng.learning.acting).
ACTING_COPIES = Layout("acting net's copies", "learn_while_acting", {
    "steps": Array("int64", ("K",)), "entropy": Array("float64", ("K",)),
    "prototypes": Array("float64", ("K", "N", "F")),
    "competence": Array("float64", ("K", "N", "A", "N")),
    "evaluation": Array("float64", ("K", "N", "A", "N")),
    "termination": Array("float64", ("K", "N", "A", "N")),
    "transition_counts": Array("int64", ("K", "N", "A", "N")),
    "visits": Array("int64", ("K", "N", "A")),
    "discount": _SCALAR_F, "untried_value": _SCALAR_F, "eta_min": _SCALAR_F,
})
# JSON: scalars are "float64"/"int64", lists of numbers have shape ("R",) and so on.
DIMENSION = Layout("correlation dimension", "dimension", {
    "dimension": _SCALAR_F, "fit_intercept": _SCALAR_F,
    "n_points": _SCALAR_I, "n_pairs": _SCALAR_I, "theiler_window": _SCALAR_I,
    "radii": Array("float64", ("R",)), "correlation_sums": Array("float64", ("R",)),
    "local_slopes": Array("float64", ("R",)), "fit_range": Array("float64", (2,)),
})


# The trial records (data/processed/seed{S}/trials_{net}.csv) of
# mcng.experiment.trials.run_trial_set: ``side`` is left, right or the name of one of the
# scenario's safe starts; after the pose,
# command and outcome come the F sensory values of the step, sensor_0 ... sensor_{F-1}.
TRIALS_COLUMNS = ("side", "start", "step", "x", "y", "heading", "command", "assembly", "reward",
                  "collision", "goal_reached",
                  *(f"{SENSORY_PREFIX}{i}" for i in range(KNOWN_DIMS["F"])))


class IntermediateError(RuntimeError):
    """An intermediate file that is missing, unreadable or not of its declared layout."""


def _remedy(path: Path, layout: Layout) -> str:
    return (f"delete {path} and run the workflow again: the {layout.stage} stage will "
            "recompute it (and everything that depends on it)")


def _damaged(path: Path, layout: Layout, what: str) -> IntermediateError:
    return IntermediateError(f"{path}: damaged {layout.name} ({what}); {_remedy(path, layout)}")


def load_intermediate(path: str | os.PathLike[str], layout: Layout,
                      **dims: int) -> dict[str, Any]:
    """Read an ``.npz`` or ``.json`` intermediate and check it against ``layout``.

    ``dims`` fix symbolic sizes beyond :data:`KNOWN_DIMS` (e.g. ``N=30``).  Returns the
    arrays (JSON: the parsed values, numbers as in the file).  Raises
    :class:`IntermediateError` naming the file, the problem and what to do.
    """
    path = Path(path)
    if not path.is_file():
        raise IntermediateError(f"{path}: {layout.name} missing; run the workflow, whose "
                                f"{layout.stage} stage writes it")
    if path.suffix == ".json":
        values = _read_json(path, layout)
        arrays = {key: np.asarray(value) for key, value in values.items()
                  if key in layout.arrays}
    else:
        values = arrays = _read_npz(path, layout)
    problem = layout_problem(arrays, layout, {**KNOWN_DIMS, **dims},
                             json_numbers=path.suffix == ".json")
    if problem is not None:
        raise _damaged(path, layout, problem)
    return values


def _read_npz(path: Path, layout: Layout) -> dict[str, np.ndarray]:
    try:
        return load_npz(path)
    except (OSError, EOFError, ValueError, zipfile.BadZipFile, zlib.error) as error:
        raise _damaged(path, layout, f"unreadable: {type(error).__name__}: {error}") from error


def _read_json(path: Path, layout: Layout) -> dict[str, Any]:
    try:
        with open(path, encoding="utf-8") as handle:
            values = json.load(handle)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise _damaged(path, layout, f"unreadable: {type(error).__name__}: {error}") from error
    if not isinstance(values, dict):
        raise _damaged(path, layout, f"expected a JSON object, got {type(values).__name__}")
    return values


def layout_problem(arrays: Mapping[str, np.ndarray], layout: Layout,
                   dims: Mapping[str, int] | None = None, json_numbers: bool = False) -> str | None:
    """What is wrong with ``arrays`` for ``layout`` (the first problem found), or None.

    With ``json_numbers`` an integer stands for a float (JSON writes 4.0 as 4 in places).
    """
    missing = sorted(set(layout.arrays) - set(arrays))
    if missing:
        return f"missing {', '.join(repr(key) for key in missing)}"
    sizes = dict(dims or {})
    for key, spec in layout.arrays.items():
        array = arrays[key]
        if not _dtype_matches(array, spec.dtype, json_numbers):
            return f"{key!r} has dtype {array.dtype}, expected {spec.dtype}"
        if array.ndim != len(spec.shape):
            return f"{key!r} has shape {array.shape}, expected {_shape_text(spec.shape)}"
        for axis, (size, want) in enumerate(zip(array.shape, spec.shape, strict=True)):
            expected = sizes.setdefault(want, size) if isinstance(want, str) else want
            if size != expected:
                return (f"{key!r} has shape {array.shape}, expected {_shape_text(spec.shape)} "
                        f"with {want} = {expected} (axis {axis})")
        if array.dtype.kind == "f":
            # NaN passes every comparison a later stage makes, and fails far from the file.
            if not spec.nan_allowed and np.isnan(array).any():
                return (f"{key!r} holds NaN at {_first_index(np.isnan(array))}, where the "
                        "layout expects finite values")
            if np.isinf(array).any():
                return f"{key!r} holds infinite values at {_first_index(np.isinf(array))}"
    return None


def _first_index(mask: np.ndarray) -> str:
    """The first flagged element of ``mask`` (and how many there are), for a message."""
    where = tuple(int(i) for i in np.argwhere(mask)[0])
    count = int(mask.sum())
    return f"index {where}" + (f" and {count - 1} more" if count > 1 else "")


def _dtype_matches(array: np.ndarray, dtype: str, json_numbers: bool) -> bool:
    if dtype == "str":
        return array.dtype.kind == "U"
    if array.dtype == np.dtype(dtype):
        return True
    return json_numbers and np.dtype(dtype) == np.float64 and array.dtype.kind == "i"


def _shape_text(shape: tuple[int | str, ...]) -> str:
    return "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


def load_trials(path: str | os.PathLike[str]) -> Any:
    """Read a trials CSV (a pandas DataFrame), checking it parses and has its columns."""
    import pandas as pd

    path, layout = Path(path), Layout("trial records", "trials", {})
    if not path.is_file():
        raise IntermediateError(f"{path}: {layout.name} missing; run the workflow, whose "
                                f"{layout.stage} stage writes it")
    try:
        frame = pd.read_csv(path)
    except (OSError, UnicodeDecodeError, pd.errors.ParserError,
            pd.errors.EmptyDataError) as error:
        raise _damaged(path, layout, f"unreadable: {type(error).__name__}: {error}") from error
    missing = [column for column in TRIALS_COLUMNS if column not in frame.columns]
    if missing or frame.empty:
        raise _damaged(path, layout, f"missing columns {missing}" if missing else "no rows")
    return frame
