"""The headline tables of a run, as a regression fixture.

A run's ``reports/tables/`` holds dozens of columns written at six significant digits; what a
change must not alter unnoticed is much less: Table 1 (the winner entropy per net beside the
paper's value), every claim's verdict (with, for an undecided one, the seeds its effect would
need: what ``config/power.yaml`` is derived from), and the collision rate per net and start.
This module extracts those three tables, writes them as small CSVs with a fixed number of
decimals per column (the fixture), and compares a run with a fixture: numbers at the precision
the fixture writes them, everything else exactly, every difference named by table, row and column.

A change that alters a random stream is allowed to change the fixture: it rewrites it in the
same commit and says why in ``benchmarks/HISTORY.md`` (``tests/regression/README.md``).

    python -m mcng.report.headline write reports/tables tests/regression/default
    python -m mcng.report.headline check reports/tables tests/regression/default

``check`` exits with 1 and lists the differences when there are any, with 2 when a table
cannot be read.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import re
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from mcng.common.io import write_text

# A value of a headline table: a number, a word, or None (an empty field).
Value = float | int | str | None
Row = dict[str, Value]
# The headline tables by file name, rows in the run's order.
Headline = dict[str, list[Row]]


class HeadlineError(Exception):
    """A run's tables or a fixture cannot be read as headline tables."""


@dataclass(frozen=True)
class Column:
    """A column of a headline table: its name and, for a number, how it is written.

    ``decimals`` is the number of decimals of a float (the precision it is compared at);
    None writes the value as it is (integers, words).
    """

    name: str
    decimals: int | None = None


@dataclass(frozen=True)
class TableSpec:
    """A headline table: its file name, the columns that identify a row, and its columns."""

    name: str
    key: tuple[str, ...]
    columns: tuple[Column, ...]
    source: str  # the run's table it is extracted from

    @property
    def column_names(self) -> list[str]:
        return [column.name for column in self.columns]


ENTROPY = TableSpec(
    name="entropy.csv",
    key=("net",),
    columns=(Column("net"), Column("control"), Column("lambda_final"), Column("steps"),
             Column("n_seeds"), Column("entropy_mean", 4), Column("entropy_sd", 4),
             Column("paper_entropy", 4), Column("h_max", 4), Column("m", 3),
             Column("capped_fraction", 4)),
    source="entropy.csv",
)
CLAIMS = TableSpec(
    name="claims.csv",
    key=("id",),
    columns=(Column("id"), Column("source"), Column("verdict"), Column("effect", 3),
             Column("seeds_needed", 0)),
    source="claims.csv",
)
BEHAVIOUR = TableSpec(
    name="behaviour.csv",
    key=("net", "side"),
    columns=(Column("net"), Column("side"), Column("n_seeds"), Column("n_trials"),
             Column("collisions"), Column("collision_rate", 3), Column("collision_low", 3),
             Column("collision_high", 3)),
    source="behaviour.csv",
)
TABLES: tuple[TableSpec, ...] = (ENTROPY, CLAIMS, BEHAVIOUR)
_SPECS = {spec.name: spec for spec in TABLES}


# --- extraction from a run's tables -------------------------------------------------------------


def _read_csv(path: Path) -> list[dict[str, str]]:
    try:
        with open(path, encoding="utf-8", newline="") as handle:
            return list(csv.DictReader(handle))
    except FileNotFoundError:
        raise HeadlineError(f"{path}: no such file") from None


def _require(path: Path, rows: Sequence[Mapping[str, str]], columns: Iterable[str]) -> None:
    if not rows:
        raise HeadlineError(f"{path}: no rows")
    missing = [name for name in columns if name not in rows[0]]
    if missing:
        raise HeadlineError(f"{path}: missing columns {missing}")


def _number(text: str) -> float | None:
    return None if text == "" else float(text)


def _integer(text: str) -> int | None:
    return None if text == "" else int(float(text))


def _word(text: str) -> str | None:
    return None if text == "" else text


def _entropy_rows(path: Path) -> list[Row]:
    """Table 1 in long form: one row per net, the plain NG's once (its own steps' row)."""
    rows = _read_csv(path)
    _require(path, rows, ("steps", "net_ng", "entropy_ng_mean", "entropy_ng_sd",
                          "net_controlled", "control", "lambda_final", "m_mean",
                          "entropy_controlled_mean", "entropy_controlled_sd", "h_max",
                          "paper_entropy_ng", "paper_entropy_controlled",
                          "capped_fraction_mean", "n_seeds"))
    plain: list[Row] = []
    controlled: list[Row] = []
    for row in rows:
        if row["net_ng"] and all(other["net"] != row["net_ng"] for other in plain):
            plain.append({
                "net": row["net_ng"], "control": None, "lambda_final": None,
                "steps": _integer(row["steps"]), "n_seeds": _integer(row["n_seeds"]),
                "entropy_mean": _number(row["entropy_ng_mean"]),
                "entropy_sd": _number(row["entropy_ng_sd"]),
                "paper_entropy": _number(row["paper_entropy_ng"]),
                "h_max": _number(row["h_max"]), "m": None, "capped_fraction": None,
            })
        controlled.append({
            "net": row["net_controlled"], "control": _word(row["control"]),
            "lambda_final": _word(row["lambda_final"]), "steps": _integer(row["steps"]),
            "n_seeds": _integer(row["n_seeds"]),
            "entropy_mean": _number(row["entropy_controlled_mean"]),
            "entropy_sd": _number(row["entropy_controlled_sd"]),
            "paper_entropy": _number(row["paper_entropy_controlled"]),
            "h_max": _number(row["h_max"]), "m": _number(row["m_mean"]),
            "capped_fraction": _number(row["capped_fraction_mean"]),
        })
    return plain + controlled


def _claims_rows(path: Path) -> list[Row]:
    rows = _read_csv(path)
    _require(path, rows, ("id", "source", "verdict", "effect", "seeds_needed"))
    return [{"id": row["id"], "source": row["source"], "verdict": row["verdict"],
             "effect": _number(row["effect"]), "seeds_needed": _number(row["seeds_needed"])}
            for row in rows]


def _behaviour_rows(path: Path) -> list[Row]:
    rows = _read_csv(path)
    _require(path, rows, ("net", "side", "n_seeds", "n_trials", "collisions", "collision_rate",
                          "collision_low", "collision_high"))
    return [{"net": row["net"], "side": row["side"], "n_seeds": _integer(row["n_seeds"]),
             "n_trials": _integer(row["n_trials"]), "collisions": _integer(row["collisions"]),
             "collision_rate": _number(row["collision_rate"]),
             "collision_low": _number(row["collision_low"]),
             "collision_high": _number(row["collision_high"])} for row in rows]


_EXTRACTORS: dict[str, Callable[[Path], list[Row]]] = {
    ENTROPY.name: _entropy_rows,
    CLAIMS.name: _claims_rows,
    BEHAVIOUR.name: _behaviour_rows,
}


def headline_from_files(entropy: str | Path, claims: str | Path,
                        behaviour: str | Path) -> Headline:
    """The headline tables from a run's ``entropy.csv``, ``claims.csv`` and ``behaviour.csv``."""
    paths = {ENTROPY.name: Path(entropy), CLAIMS.name: Path(claims),
             BEHAVIOUR.name: Path(behaviour)}
    headline: Headline = {}
    for spec in TABLES:
        try:
            headline[spec.name] = _EXTRACTORS[spec.name](paths[spec.name])
        except ValueError as error:  # a number that is not one
            raise HeadlineError(f"{paths[spec.name]}: {error}") from None
    return headline


def headline_tables(tables_dir: str | Path) -> Headline:
    """The headline tables of the run whose tables are in ``tables_dir`` (``reports/tables``)."""
    directory = Path(tables_dir)
    if not directory.is_dir():
        raise HeadlineError(f"{directory}: not a directory of tables")
    return headline_from_files(*(directory / spec.source for spec in TABLES))


# --- the fixture's text ---------------------------------------------------------------------


def format_value(value: Value, decimals: int | None) -> str:
    """A value as a fixture writes it: a float with ``decimals`` decimals, None as ''."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if decimals is not None and isinstance(value, float | int):
        return f"{float(value):.{decimals}f}"
    return str(value)


def headline_csv(spec: TableSpec, rows: Iterable[Row]) -> str:
    """The text of one headline table: its columns, one line a row, fixed decimals."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(spec.column_names)
    for row in rows:
        writer.writerow([format_value(row.get(column.name), column.decimals)
                         for column in spec.columns])
    return buffer.getvalue()


def write_fixture(headline: Headline, fixture_dir: str | Path) -> list[Path]:
    """Write the headline tables into ``fixture_dir``; the paths written."""
    directory = Path(fixture_dir)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for spec in TABLES:
        path = directory / spec.name
        write_text(path, headline_csv(spec, headline[spec.name]))
        written.append(path)
    return written


def read_fixture(fixture_dir: str | Path) -> dict[str, list[dict[str, str]]]:
    """A fixture's tables as text: per file name, its rows as column → field."""
    directory = Path(fixture_dir)
    if not directory.is_dir():
        raise HeadlineError(f"{directory}: no fixture directory")
    return {spec.name: _read_csv(directory / spec.name) for spec in TABLES}


def fixture_headline(fixture_dir: str | Path) -> Headline:
    """A fixture read back as headline tables (numbers as floats at the precision written), so
    that what renders a run's headline renders a fixture's too."""
    headline: Headline = {}
    for name, rows in read_fixture(fixture_dir).items():
        spec = _SPECS[name]
        parsed = []
        for row in rows:
            values: Row = {}
            for column in spec.columns:
                text = row.get(column.name, "")
                if text == "":
                    values[column.name] = None
                elif column.decimals is not None:
                    values[column.name] = float(text)
                else:
                    values[column.name] = int(text) if re.fullmatch(r"-?\d+", text) else text
            parsed.append(values)
        headline[name] = parsed
    return headline


# --- comparison -----------------------------------------------------------------------------

_DECIMAL = re.compile(r"^-?\d+(?:\.(\d+))?$")


@dataclass(frozen=True)
class Difference:
    """One way a run differs from a fixture."""

    table: str
    row: str | None  # the row's key, as "net=ng, side=right"; None for the table itself
    column: str | None
    message: str

    def __str__(self) -> str:
        where = ", ".join(part for part in (self.table, self.row and f"row {self.row}",
                                            self.column and f"column {self.column}") if part)
        return f"{where}: {self.message}"


def _key(spec: TableSpec, row: Mapping[str, object]) -> tuple[str, ...]:
    return tuple(str(row.get(name) if row.get(name) is not None else "") for name in spec.key)


def _key_text(spec: TableSpec, key: tuple[str, ...]) -> str:
    return ", ".join(f"{name}={value}" for name, value in zip(spec.key, key, strict=True))


def _cell_difference(expected: str, actual: Value) -> str | None:
    """Why ``actual`` (a run's value) differs from ``expected`` (a fixture's field), or None.

    A field written as a decimal number is compared at its own number of decimals; anything
    else as text.
    """
    match = _DECIMAL.match(expected)
    if match and isinstance(actual, float | int) and not isinstance(actual, bool):
        decimals = len(match.group(1) or "")
        written = format_value(actual, decimals)
        if written == expected:
            return None
        # A negative zero after rounding is the same number as zero.
        if float(written) == float(expected):
            return None
        raw = f" ({actual:.6g})" if isinstance(actual, float) else ""
        return f"fixture {expected}, run {written}{raw}"
    written = format_value(actual, None)
    if written == expected:
        return None
    return f"fixture {expected!r}, run {written!r}"


def compare_table(spec: TableSpec, expected: Sequence[Mapping[str, str]],
                  actual: Sequence[Row]) -> list[Difference]:
    """Every difference between a fixture's table (text) and a run's (values)."""
    differences: list[Difference] = []
    fixture_columns = list(expected[0]) if expected else spec.column_names
    missing_columns = [c for c in spec.column_names if c not in fixture_columns]
    extra_columns = [c for c in fixture_columns if c not in spec.column_names]
    for column in missing_columns:
        differences.append(Difference(spec.name, None, column, "not in the fixture"))
    for column in extra_columns:
        differences.append(Difference(spec.name, None, column,
                                      "in the fixture, not a headline column"))
    compared = [c for c in spec.column_names if c in fixture_columns]

    expected_rows = _rows_by_key(spec, expected, "fixture", differences)
    actual_rows = _rows_by_key(spec, actual, "run", differences)

    for key, row in expected_rows.items():
        if key not in actual_rows:
            differences.append(Difference(spec.name, _key_text(spec, key), None,
                                          "in the fixture, missing from the run"))
            continue
        for column in compared:
            problem = _cell_difference(row.get(column) or "", actual_rows[key].get(column))
            if problem:
                differences.append(Difference(spec.name, _key_text(spec, key), column, problem))
    for key in actual_rows:
        if key not in expected_rows:
            differences.append(Difference(spec.name, _key_text(spec, key), None,
                                          "in the run, not in the fixture"))
    return differences


def _rows_by_key(spec: TableSpec, rows: Iterable[Mapping[str, object]], where: str,
                 differences: list[Difference]) -> dict[tuple[str, ...], Mapping[str, object]]:
    """``rows`` by their key; a key seen twice is added to ``differences`` (the later row
    wins)."""
    by_key: dict[tuple[str, ...], Mapping[str, object]] = {}
    for row in rows:
        key = _key(spec, row)
        if key in by_key:
            differences.append(Difference(spec.name, _key_text(spec, key), None,
                                          f"twice in the {where}"))
        by_key[key] = row
    return by_key


def compare(fixture: Mapping[str, Sequence[Mapping[str, str]]],
            headline: Headline) -> list[Difference]:
    """Every difference between a fixture (:func:`read_fixture`) and a run's headline tables."""
    return [difference for spec in TABLES
            for difference in compare_table(spec, fixture[spec.name], headline[spec.name])]


def check(tables_dir: str | Path, fixture_dir: str | Path) -> list[Difference]:
    """Every difference between the run in ``tables_dir`` and the fixture in ``fixture_dir``."""
    return compare(read_fixture(fixture_dir), headline_tables(tables_dir))


# --- command line ---------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m mcng.report.headline",
        description="Write a run's headline tables as a fixture, or check a run against one.")
    parser.add_argument("action", choices=("write", "check"),
                        help="write: TABLES_DIR's headline tables into FIXTURE_DIR; "
                             "check: list every difference between them (exit status 1)")
    parser.add_argument("tables_dir", metavar="TABLES_DIR",
                        help="a run's tables (reports/tables)")
    parser.add_argument("fixture_dir", metavar="FIXTURE_DIR",
                        help="the fixture (e.g. tests/regression/default)")
    args = parser.parse_args(argv)
    try:
        if args.action == "write":
            for path in write_fixture(headline_tables(args.tables_dir), args.fixture_dir):
                print(f"wrote {path}")
            return 0
        differences = check(args.tables_dir, args.fixture_dir)
    except HeadlineError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if differences:
        print(f"{len(differences)} difference(s) between the run in {args.tables_dir} and the "
              f"fixture {args.fixture_dir}:")
        for difference in differences:
            print(f"  {difference}")
        print("If the change is intended, rewrite the fixture with "
              f"`python -m mcng.report.headline write {args.tables_dir} {args.fixture_dir}` "
              "and say why in benchmarks/HISTORY.md (tests/regression/README.md).")
        return 1
    print(f"the run in {args.tables_dir} matches the fixture {args.fixture_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
