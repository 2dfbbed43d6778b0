"""Checks of the output tables: declared columns and types, and the replication's invariants.

The declared schema (``workflow/schemas/tables.yaml``) lists, per table, every column with its
type (``int``, ``float``, ``bool``, ``str``) and whether it may be empty.  The invariants are
the facts any correct run satisfies whatever the data: 0 ≤ H ≤ ln N, rates and probabilities in
[0, 1], interval bounds around their estimate.  Whether magnification control *raises* the
entropy is a result of the replication, so it is reported by :func:`result_checks` separately
from the structural problems.

Run as ``python -m mcng.report.checks reports/tables workflow/schemas/tables.yaml``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from mcng.common.yaml_files import load_yaml
from mcng.experiment.verdicts import VERDICTS

_TOLERANCE = 1e-9

_PARSERS: dict[str, Callable[[pd.Series], pd.Series]] = {
    "int": lambda s: pd.to_numeric(s, errors="raise").astype("Int64"),
    "float": lambda s: pd.to_numeric(s, errors="raise").astype(float),
    "bool": lambda s: s.map({"True": True, "False": False, "true": True, "false": False,
                             True: True, False: False}),
    "str": lambda s: s.astype("string"),
}


def _column_problems(name: str, frame: pd.DataFrame, spec: Mapping[str, Any]) -> list[str]:
    problems = []
    declared = list(spec["columns"])
    missing = [c for c in declared if c not in frame.columns]
    extra = [c for c in frame.columns if c not in declared]
    if missing:
        problems.append(f"{name}: missing columns {missing}")
    if extra:
        problems.append(f"{name}: undeclared columns {extra}")
    for column in (c for c in declared if c in frame.columns):
        kind, nullable = _kind(spec["columns"][column])
        values = frame[column]
        present = values[values.notna() & (values.astype(str) != "")]
        if not nullable and len(present) != len(values):
            problems.append(f"{name}.{column}: {len(values) - len(present)} empty value(s)")
        try:
            parsed = _PARSERS[kind](present.astype(str) if kind != "str" else present)
        except (ValueError, TypeError) as error:
            problems.append(f"{name}.{column}: not {kind}: {error}")
            continue
        if kind == "bool" and parsed.isna().any():
            problems.append(f"{name}.{column}: not bool: {sorted(set(present[parsed.isna()]))}")
        if kind == "int" and len(present):
            as_float = pd.to_numeric(present, errors="coerce")
            if not np.allclose(as_float, np.round(as_float)):
                problems.append(f"{name}.{column}: not int")
    if not len(frame):
        problems.append(f"{name}: no rows")
    return problems


def _kind(declaration: str) -> tuple[str, bool]:
    nullable = declaration.endswith("?")
    kind = declaration.rstrip("?")
    if kind not in _PARSERS:
        raise ValueError(f"unknown column type {declaration!r} in the table schema")
    return kind, nullable


def _in_unit_interval(frame: pd.DataFrame, name: str, columns: list[str]) -> list[str]:
    problems = []
    for column in columns:
        values = pd.to_numeric(frame[column], errors="coerce").dropna()
        bad = values[(values < -_TOLERANCE) | (values > 1 + _TOLERANCE)]
        if len(bad):
            problems.append(f"{name}.{column}: values outside [0, 1]: {bad.tolist()[:5]}")
    return problems


def _ordered(frame: pd.DataFrame, name: str, low: str, mid: str, high: str) -> list[str]:
    ok = ((frame[low] <= frame[mid] + _TOLERANCE) & (frame[mid] <= frame[high] + _TOLERANCE))
    ok |= frame[[low, mid, high]].isna().any(axis=1)
    return [] if ok.all() else [f"{name}: {low} <= {mid} <= {high} fails in rows "
                                f"{frame.index[~ok].tolist()}"]


def _entropy_bounds(frame: pd.DataFrame, name: str, columns: list[str]) -> list[str]:
    problems = []
    h_max = np.log(frame["n_units"].astype(float))
    for column in columns:
        values = frame[column]
        bad = values.notna() & ((values < -_TOLERANCE) | (values > h_max + _TOLERANCE))
        if bad.any():
            problems.append(f"{name}.{column}: outside [0, ln N] in rows "
                            f"{frame.index[bad].tolist()}")
    if not np.allclose(frame["h_max"], h_max, atol=1e-6):
        problems.append(f"{name}.h_max: differs from ln(n_units)")
    return problems


def _verdict_problems(claims: pd.DataFrame, name: str = "claims") -> list[str]:
    """A verdict is one of the three of :mod:`mcng.experiment.behaviour`; anything else is a bug."""
    if "verdict" not in claims.columns:
        return []
    bad = claims[~claims["verdict"].isin(VERDICTS)]
    ids = bad["id"].tolist() if "id" in claims.columns else bad.index.tolist()
    return [] if bad.empty else [
        f"{name}.verdict: {sorted(set(bad['verdict'].astype(str)))} in claims {ids} is not "
        f"one of {list(VERDICTS)}"]


def _adjustment_problems(claims: pd.DataFrame, name: str) -> list[str]:
    """An adjusted p-value is never below its raw one, and exists exactly where it does."""
    if not {"p_value", "p_adjusted"} <= set(claims.columns):
        return []
    raw, adjusted = (claims[c].astype(float) for c in ("p_value", "p_adjusted"))
    bad = (adjusted < raw - _TOLERANCE) | (raw.isna() != adjusted.isna())
    ids = claims["id"][bad].tolist() if "id" in claims.columns else claims.index[bad].tolist()
    return [f"{name}.p_adjusted: below p_value or missing where it is not in claims {ids}"] \
        if bad.any() else []


def invariant_problems(tables: Mapping[str, pd.DataFrame]) -> list[str]:
    """Violations of what any correct run satisfies."""
    problems: list[str] = []
    if "entropy" in tables:
        problems += _entropy_bounds(tables["entropy"], "entropy",
                                    ["entropy_ng_mean", "entropy_controlled_mean",
                                     "entropy_controlled_min", "entropy_controlled_max"])
    if "entropy_by_seed" in tables:
        problems += _entropy_bounds(tables["entropy_by_seed"], "entropy_by_seed", ["entropy"])
    if "magnification" in tables:
        frame = tables["magnification"]
        bad = (frame["entropy"] < -_TOLERANCE) | (frame["entropy"] > frame["entropy_max"]
                                                  + _TOLERANCE)
        if bad.any():
            problems.append(f"magnification.entropy: outside [0, entropy_max] in rows "
                            f"{frame.index[bad].tolist()}")
    if "sweep" in tables:
        frame = tables["sweep"]
        problems += _entropy_bounds(frame, "sweep",
                                    ["entropy_mean"])
        problems += _in_unit_interval(frame, "sweep", ["entropy_fraction", "collision_rate",
                                                       "goal_rate"])
        problems += _ordered(frame, "sweep", "collision_low", "collision_rate", "collision_high")
    for name in ("behaviour", "behaviour_by_seed"):
        if name not in tables:
            continue
        frame = tables[name]
        rates = [c for c in frame.columns if c.endswith("_rate") or c.endswith("_low")
                 or c.endswith("_high")]
        problems += _in_unit_interval(frame, name, rates)
        for prefix in ("collision", "goal"):
            problems += _ordered(frame, name, f"{prefix}_low", f"{prefix}_rate",
                                 f"{prefix}_high")
    for name in ("claims", "sensitivity"):
        if name in tables:
            problems += _in_unit_interval(tables[name], name, [
                c for c in ("p_value", "p_adjusted") if c in tables[name].columns])
            problems += _verdict_problems(tables[name], name)
            problems += _adjustment_problems(tables[name], name)
    if "contrast" in tables:
        frame = tables["contrast"]
        problems += _in_unit_interval(frame, "contrast", ["net_rate", "reference_rate",
                                                          "p_value"])
        problems += _ordered(frame, "contrast", "low", "difference", "high")
        problems += _verdict_problems(frame, "contrast")
    if "learning_curves" in tables:
        frame = tables["learning_curves"]
        problems += _in_unit_interval(frame, "learning_curves",
                                      ["collision_rate", "collision_low", "collision_high"])
        problems += _ordered(frame, "learning_curves", "collision_low", "collision_rate",
                             "collision_high")
    if "sensory" in tables:
        frame = tables["sensory"]
        shares = [c for c in frame.columns if c.endswith("_share") or c.startswith("share_")]
        problems += _in_unit_interval(frame, "sensory", shares)
        kinds = frame[[c for c in frame.columns if c.startswith("share_")]].sum(axis=1)
        if not np.allclose(kinds, 1.0, atol=1e-6):
            problems.append("sensory: the shares of the kinds of situation do not sum to 1")
    if "clearance_histogram" in tables and not np.isclose(
            tables["clearance_histogram"]["share"].sum(), 1.0, atol=1e-6):
        problems.append("clearance_histogram.share: does not sum to 1")
    for name in ("representation", "representation_by_seed"):
        if name in tables:
            problems += _in_unit_interval(tables[name], name, [
                c for c in ("unit_share_near", "data_share_near", "p_value")
                if c in tables[name].columns])
    if "trial_metrics" in tables:
        problems += _in_unit_interval(tables["trial_metrics"], "trial_metrics",
                                      ["turn_fraction"])
    return problems


def magnification_checks(frame: pd.DataFrame) -> list[str]:
    """α' against α(m+1) within THEORY_TOLERANCE, on the rows where the theory is claimed
    to hold (:func:`mcng.experiment.magnification.theory_claimed`), as pass/fail lines."""
    from mcng.experiment.magnification import THEORY_TOLERANCE, theory_claimed

    lines = []
    for row in frame[theory_claimed(frame)].itertuples(index=False):
        miss = abs(row.alpha_measured - row.alpha_theory)
        status = "PASS" if miss <= THEORY_TOLERANCE else "FAIL"
        lines.append(f"{status}: magnification, {row.control} rule, lambda_f = "
                     f"{row.lambda_final:g}, {row.dim}-D, m = {row.m:g}: alpha' "
                     f"{row.alpha_measured:.3f} against {row.alpha_theory:.3f} "
                     f"(tolerance {THEORY_TOLERANCE:g})")
    return lines


def result_checks(tables: Mapping[str, pd.DataFrame]) -> list[str]:
    """The replication's headline results, stated as pass/fail lines (not structural errors):
    controlled entropy above plain in every seed, and the magnification theory where it is
    claimed to hold."""
    lines = []
    entropy = tables.get("entropy")
    if entropy is not None:
        for row in entropy.itertuples(index=False):
            status = "PASS" if row.seeds_controlled_above == row.n_seeds else "FAIL"
            lines.append(f"{status}: {row.net_controlled} entropy above {row.compared_with} in "
                         f"{row.seeds_controlled_above}/{row.n_seeds} seeds")
    if "magnification" in tables:
        lines += magnification_checks(tables["magnification"])
    return lines


def load_tables(directory: str | Path, schema: Mapping[str, Any]) -> dict[str, pd.DataFrame]:
    """Read every table the schema declares that exists under ``directory``."""
    tables = {}
    for name in schema["tables"]:
        path = Path(directory) / f"{name}.csv"
        if path.is_file():
            tables[name] = pd.read_csv(path, keep_default_na=True)
    return tables


def table_problems(directory: str | Path, schema_path: str | Path,
                   required: bool = True) -> list[str]:
    """Every structural or invariant problem of the tables in ``directory``."""
    with open(schema_path, encoding="utf-8") as handle:
        schema = load_yaml(handle)
    tables = load_tables(directory, schema)
    problems = [f"{name}: table missing" for name, spec in schema["tables"].items()
                if required and name not in tables and not spec.get("optional", False)]
    for name, frame in tables.items():
        problems += _column_problems(name, frame, schema["tables"][name])
    if not problems:
        problems += invariant_problems(tables)
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tables", help="directory of the CSV tables (reports/tables)")
    parser.add_argument("schema", help="the declared table schema (workflow/schemas/tables.yaml)")
    parser.add_argument("--strict", action="store_true",
                        help="fail also when a headline result fails (controlled entropy not "
                             "above plain in every seed; alpha' off alpha(m+1) where claimed)")
    args = parser.parse_args(argv)
    problems = table_problems(args.tables, args.schema)
    for problem in problems:
        print(f"PROBLEM: {problem}")
    if problems:
        return 1
    with open(args.schema, encoding="utf-8") as handle:
        schema = load_yaml(handle)
    results = result_checks(load_tables(args.tables, schema))
    for line in results:
        print(line)
    print(f"tables in {args.tables}: columns, types and invariants OK")
    failed = [line for line in results if line.startswith("FAIL")]
    return 1 if args.strict and failed else 0


if __name__ == "__main__":
    sys.exit(main())
