"""A run's results in Markdown, rendered from its headline tables, so that no result is typed
by hand.

:func:`render_summary` writes ``reports/summary.md`` (the workflow's ``summary`` rule): Table 1
beside the paper's values, the verdict counts and every claim's verdict, and the collision rate
per net and start.  :func:`render_readme_block` writes the README's results block (Table 1 and
a few lines) from a regression fixture and, given one, the contrast run's summary
(:func:`contrast_lines`), and :func:`replace_block` puts it between the README's
marker lines.  Both render the headline tables of :mod:`mcng.report.headline`, at the decimals
the fixture writes, so a run and its fixture render the same text.

    python -m mcng.report.summary run reports/tables reports/summary.md
    python -m mcng.report.summary readme README.md tests/regression/default \
        [--contrast tests/regression/contrast/contrast_summary.csv] [--check]

``readme --check`` exits with 1 and shows the difference when the README's block is not the
fixture's rendering, with 2 when the README has no block or a table cannot be read.
"""

from __future__ import annotations

import argparse
import csv
import difflib
import sys
from collections import Counter
from collections.abc import Iterable, Sequence
from pathlib import Path

from mcng.common.io import write_text
from mcng.experiment.verdicts import VERDICTS
from mcng.report.headline import (
    BEHAVIOUR,
    CLAIMS,
    ENTROPY,
    Headline,
    HeadlineError,
    Row,
    TableSpec,
    Value,
    fixture_headline,
    format_value,
    headline_tables,
)

BEGIN = "<!-- results:begin -->"
END = "<!-- results:end -->"
_NONE = "—"


class BlockError(Exception):
    """A text has no well-formed results block."""


def _decimals(spec: TableSpec, column: str) -> int | None:
    return next(c.decimals for c in spec.columns if c.name == column)


def _value(spec: TableSpec, row: Row, column: str, empty: str = _NONE) -> str:
    text = format_value(row.get(column), _decimals(spec, column))
    return text or empty


def _table(header: Sequence[str], align: Sequence[str], rows: Iterable[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---:" if a == "r" else "---" for a in align) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def _rule(row: Row) -> str:
    if row.get("control") is None:
        return "plain NG"
    return f"{row['control']}, λ_f = {row['lambda_final']}"


def _entropy(row: Row) -> str:
    mean = _value(ENTROPY, row, "entropy_mean")
    sd = format_value(row.get("entropy_sd"), _decimals(ENTROPY, "entropy_sd"))
    return f"{mean} ± {sd}" if sd else mean


def _percent(value: Value) -> str:
    if not isinstance(value, float | int):
        return _NONE
    # The fixture writes the fraction to 4 decimals: a percentage to 2.
    return f"{100 * float(value):.2f} %"


def _n_seeds(headline: Headline) -> Value:
    return headline[ENTROPY.name][0].get("n_seeds") if headline[ENTROPY.name] else None


def _seeds_text(headline: Headline) -> str:
    n = _n_seeds(headline)
    return "1 seed" if n == 1 else f"{n} seeds"


def table1(headline: Headline, *, details: bool = True, h_max: bool = False) -> str:
    """Table 1 as a Markdown table: per net the winner entropy beside the paper's value; with
    ``details``, also the magnification exponent m and the share of steps at the cap; with
    ``h_max``, the entropy's maximum in the header."""
    entropy = f"winner entropy ({_seeds_text(headline)}"
    entropy += f"; H_max {_h_max(headline)})" if h_max else ")"
    header = ["net", "rule", "steps", entropy, "paper"]
    align = ["l", "l", "r", "r", "r"]
    if details:
        header += ["m", "steps at the cap"]
        align += ["r", "r"]
    rows = []
    for row in headline[ENTROPY.name]:
        cells = [str(row["net"]), _rule(row), _value(ENTROPY, row, "steps"), _entropy(row),
                 _value(ENTROPY, row, "paper_entropy")]
        if details:
            cells += [_value(ENTROPY, row, "m"), _percent(row.get("capped_fraction"))]
        rows.append(cells)
    return _table(header, align, rows)


def _h_max(headline: Headline) -> str:
    values = {_value(ENTROPY, row, "h_max") for row in headline[ENTROPY.name]}
    return ", ".join(sorted(values))


def verdict_counts(headline: Headline) -> str:
    """How many claims got each verdict, in words: "22 supported, 18 not supported, ..."."""
    return _counts_text(Counter(str(row["verdict"]) for row in headline[CLAIMS.name]))


def _counts_text(counts: Counter[str]) -> str:
    """Verdict counts in words, in the verdicts' own order (others after, sorted)."""
    order = [v for v in VERDICTS if v in counts] + sorted(set(counts) - set(VERDICTS))
    return ", ".join(f"{counts[verdict]} {verdict}" for verdict in order)


def verdicts_by_source(headline: Headline) -> str:
    """Per source of claims (Table 1, behaviour, ...), in the claims table's order, how many
    got each verdict: "entropy 4 supported; behaviour 7 supported, 6 not supported, ..."."""
    by_source: dict[str, Counter[str]] = {}
    for row in headline[CLAIMS.name]:
        by_source.setdefault(str(row["source"]), Counter())[str(row["verdict"])] += 1
    return "; ".join(f"{source} {_counts_text(counts)}" for source, counts in by_source.items())


def claims_by_verdict(headline: Headline, source: str) -> str:
    """The ids of one source's claims grouped by verdict, in the verdicts' order: "supported:
    a, b; not supported: c"."""
    groups: dict[str, list[str]] = {}
    for row in headline[CLAIMS.name]:
        if row["source"] == source:
            groups.setdefault(str(row["verdict"]), []).append(f"`{row['id']}`")
    order = [v for v in VERDICTS if v in groups] + sorted(set(groups) - set(VERDICTS))
    return "; ".join(f"{verdict}: {', '.join(groups[verdict])}" for verdict in order)


def _sides(headline: Headline) -> list[str]:
    return list(dict.fromkeys(str(row["side"]) for row in headline[BEHAVIOUR.name]))


def _nets(headline: Headline) -> list[str]:
    return list(dict.fromkeys(str(row["net"]) for row in headline[BEHAVIOUR.name]))


def _rate(row: Row) -> str:
    rate = _value(BEHAVIOUR, row, "collision_rate")
    low = format_value(row.get("collision_low"), _decimals(BEHAVIOUR, "collision_low"))
    high = format_value(row.get("collision_high"), _decimals(BEHAVIOUR, "collision_high"))
    return f"{rate} [{low}, {high}]" if low and high else rate


def collision_table(headline: Headline) -> str:
    """The collision rate per net (rows) and start (columns), with its interval and counts."""
    cells = {(str(r["net"]), str(r["side"])): r for r in headline[BEHAVIOUR.name]}
    sides = _sides(headline)
    rows = []
    for net in _nets(headline):
        row = [net]
        for side in sides:
            found = cells.get((net, side))
            row.append(_NONE if found is None else
                       f"{_rate(found)}, {found['collisions']}/{found['n_trials']}")
        rows.append(row)
    return _table(["net", *(f"{side} start" for side in sides)], ["l"] + ["r"] * len(sides),
                  rows)


def render_summary(headline: Headline, source: str = "reports/tables") -> str:
    """``reports/summary.md``: the run's headline results in Markdown."""
    claims = headline[CLAIMS.name]
    lines = [
        "# Summary of the run",
        "",
        f"The headline results of this run ({_seeds_text(headline)}), rendered from "
        f"`{source}` by `mcng.report.summary`; `reports/report.html` has every table, figure "
        "and claim in full.",
        "",
        "## Table 1: winner entropy",
        "",
        table1(headline),
        f"The paper's values are those of its Table 1 ({_NONE}: none given). "
        f"H_max = ln N = {_h_max(headline)}. m is the control's exponent, m = 2 / d_GP with "
        "the measured dimension; the last column the share of steps whose local learning rate "
        "hit the cap ε_max; both means over seeds.",
        "",
        f"## Claims: {verdict_counts(headline)} ({len(claims)} in all)",
        "",
    ]
    for row in claims:
        effect = format_value(row.get("effect"), _decimals(CLAIMS, "effect"))
        lines.append(f"- `{row['id']}` ({row['source']}): **{row['verdict']}**"
                     + (f", effect {effect}" if effect else ""))
    lines += [
        "",
        "## Behaviour: collision rate per net and start",
        "",
        "The mean over seeds of each seed's share of trials that collided, its bootstrap "
        "interval over seeds, and the collisions out of all trials.",
        "",
        collision_table(headline),
    ]
    return "\n".join(lines)


def read_contrast_summary(path: str | Path) -> list[dict[str, str]]:
    """The rows of a contrast run's ``contrast_summary.csv`` (``mcng.experiment.contrast``)."""
    try:
        with open(path, encoding="utf-8", newline="") as handle:
            rows = list(csv.DictReader(handle))
    except FileNotFoundError:
        raise HeadlineError(f"{path}: no such file") from None
    needed = ("net", "reference", "side", "line_key", "line", "x_key", "holds_at",
              "reversed_at", "range_x", "range_difference", "range_p_adjusted",
              "range_verdict")
    missing = [name for name in needed if not rows or name not in rows[0]]
    if missing:
        raise HeadlineError(f"{path}: no rows or missing columns {missing}")
    return rows


def _contrast_line(row: dict[str, str]) -> str:
    """One line of the grid in a few words: where the interval lies below (above) zero, and
    the test over the range."""
    text = f"{row['line_key']} {float(row['line']):g}: below zero at {row['holds_at'] or 'none'}"
    if row["reversed_at"]:
        text += f", above at {row['reversed_at']}"
    return (text + f"; over {row['range_x']} {float(row['range_difference']):+.3f}, "
            f"Holm p {float(row['range_p_adjusted']):.3f}, {row['range_verdict']}")


def contrast_lines(rows: Sequence[dict[str, str]]) -> str:
    """The contrast run's result for the README: one bullet per difference and start, with
    each line of the grid (:func:`_contrast_line`)."""
    groups: dict[tuple[str, str, str], list[dict[str, str]]] = {}
    for row in rows:
        groups.setdefault((row["net"], row["reference"], row["side"]), []).append(row)
    x_key = rows[0]["x_key"]
    lines = [f"- The contrast over the planner (`config/contrast.yaml`; the seed-paired "
             f"difference in collision rate, per {x_key}; below zero the controlled net "
             "collides less; \"below zero at\": its interval excludes zero there, uncorrected; "
             "\"over\": each seed's difference averaged over the range, Holm over the "
             f"{len(rows)} lines):"]
    for (net, reference, side), group in groups.items():
        lines.append(f"  - {net} − {reference}, {side} start — "
                     + "; ".join(_contrast_line(row) for row in group) + ".")
    return "\n".join(lines) + "\n"


def render_readme_block(headline: Headline,
                        contrast: Sequence[dict[str, str]] | None = None) -> str:
    """The README's results block, short enough for the README: Table 1 (H_max in its header),
    the verdict counts, in all and by source, the collision rate of every net from every
    start, and the contrast run's summary when given (:func:`contrast_lines`)."""
    claims = headline[CLAIMS.name]
    sides = _sides(headline)
    rates = {(str(r["net"]), str(r["side"])): r for r in headline[BEHAVIOUR.name]}
    per_net = []
    for net in _nets(headline):
        values = [_value(BEHAVIOUR, rates[(net, side)], "collision_rate")
                  if (net, side) in rates else _NONE for side in sides]
        per_net.append(f"{net} {' / '.join(values)}")
    return (table1(headline, details=False, h_max=True) + "\n"
            + f"- Verdicts on the {len(claims)} claims checked: {verdict_counts(headline)} "
            + f"(by source: {verdicts_by_source(headline)}).\n"
            + f"- The behavioural claims — {claims_by_verdict(headline, 'behaviour')}.\n"
            + f"- Collision rate from the {' / '.join(sides)} start: {'; '.join(per_net)}.\n"
            + (contrast_lines(contrast) if contrast else ""))


def replace_block(text: str, block: str) -> str:
    """``text`` with the lines between its results markers replaced by ``block``.

    The markers are lines of their own, each once, the begin marker first.
    """
    lines = text.splitlines(keepends=True)
    begins = [i for i, line in enumerate(lines) if line.strip() == BEGIN]
    ends = [i for i, line in enumerate(lines) if line.strip() == END]
    if len(begins) != 1 or len(ends) != 1 or begins[0] > ends[0]:
        raise BlockError(f"needs one line {BEGIN} and, after it, one line {END} "
                         f"(found {len(begins)} and {len(ends)})")
    body = block if block.endswith("\n") or not block else block + "\n"
    return "".join(lines[:begins[0] + 1]) + body + "".join(lines[ends[0]:])


def has_block(text: str) -> bool:
    """Whether ``text`` has a well-formed results block."""
    try:
        replace_block(text, "")
    except BlockError:
        return False
    return True


def readme_text(readme: str | Path, fixture: str | Path,
                contrast: str | Path | None = None) -> tuple[str, str]:
    """The README's text now, and with its block rendered from ``fixture`` (and the contrast
    summary ``contrast``, if given)."""
    readme, fixture = Path(readme), Path(fixture)
    try:
        text = readme.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise BlockError(f"{readme}: no such file") from None
    block = render_readme_block(fixture_headline(fixture),
                                None if contrast is None else read_contrast_summary(contrast))
    try:
        return text, replace_block(text, block)
    except BlockError as error:
        raise BlockError(f"{readme}: {error}") from None


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m mcng.report.summary",
                                     description="Render a run's results in Markdown.")
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="write a run's summary (what the summary rule does)")
    run.add_argument("tables_dir", metavar="TABLES_DIR", help="the run's tables (reports/tables)")
    run.add_argument("output", metavar="OUTPUT", help="the Markdown file (reports/summary.md)")
    readme = commands.add_parser("readme", help="rewrite the README's results block")
    readme.add_argument("readme", metavar="README", help="README.md")
    readme.add_argument("fixture", metavar="FIXTURE_DIR",
                        help="the fixture it quotes (tests/regression/default)")
    readme.add_argument("--contrast", metavar="CONTRAST_SUMMARY",
                        help="a contrast run's contrast_summary.csv "
                             "(tests/regression/contrast/contrast_summary.csv)")
    readme.add_argument("--check", action="store_true",
                        help="only compare: exit status 1 if the block differs")
    args = parser.parse_args(argv)
    try:
        if args.command == "run":
            write_text(args.output, render_summary(headline_tables(args.tables_dir),
                                                   Path(args.tables_dir).as_posix()))
            print(f"wrote {args.output}")
            return 0
        old, new = readme_text(args.readme, args.fixture, args.contrast)
    except (HeadlineError, BlockError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if args.check:
        if old == new:
            print(f"{args.readme}: the results block is the rendering of {args.fixture}")
            return 0
        sys.stdout.writelines(difflib.unified_diff(
            old.splitlines(keepends=True), new.splitlines(keepends=True),
            fromfile=f"{args.readme} (now)", tofile=f"{args.readme} (from {args.fixture})"))
        print(f"{args.readme}: the results block is not the rendering of {args.fixture}; "
              f"rewrite it with `python -m mcng.report.summary readme {args.readme} "
              f"{args.fixture}"
              + (f" --contrast {args.contrast}" if args.contrast else "") + "`")
        return 1
    if old != new:
        write_text(args.readme, new)
        print(f"{args.readme}: results block rewritten from {args.fixture}")
    else:
        print(f"{args.readme}: results block already current")
    return 0


if __name__ == "__main__":
    sys.exit(main())
