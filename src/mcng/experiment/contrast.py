"""The contrast over the planner: does a controlled map collide less than the plain one, and
over which of the planner's settings?

The paper's application claim is a difference between nets (mcNG1 passes where NG collides),
and our planner has settings the paper does not fix (the anticipation depth, the collision
penalty).  So the claim is judged as a curve: on a grid of planner settings (the sensitivity
run's ``sensitivity.grid``), per start side and setting, the seed-paired difference in
collision rate of each controlled net and its plain counterpart, with its interval over seeds
(:func:`contrast_table`; the interval and the one-sided test are :func:`mcng.experiment.
seedstats.seed_test`'s, as every behavioural verdict's).

Two readings of the curve, kept apart:

- **Per setting** (descriptive): where the difference is below zero with its interval
  excluding zero, and where above zero so (the controlled net collides more).  A grid of
  twelve depths read point by point finds some by chance, so each point's p-value is also
  Holm-adjusted over its line (``p_adjusted``, ``verdict_adjusted``).
- **Over the range** (the test of the question "does the claim hold over the planner's
  range?"): per seed, the difference averaged over every x of the line, tested once per line,
  and Holm-adjusted over every line of every pair and side (:func:`contrast_ranges`).  One test
  per line asks the question the grid was built for without letting the curve pick its range.

The seed is the unit: a seed's nets share their start poses and noise seeds, so the difference
is taken within a seed, then averaged.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from mcng.experiment.multiplicity import holm_adjusted
from mcng.experiment.net_names import NET_ORDER, net_label
from mcng.experiment.seedstats import seed_test, verdict
from mcng.experiment.verdicts import SUPPORTED

# The starts the claim is about (the paper's Figure 3).
SIDES = ("left", "right")
COLUMNS = ("variant", "x_key", "x", "line_key", "line", "side", "net", "reference", "n_seeds",
           "net_rate", "reference_rate", "difference", "low", "high", "p_value", "verdict",
           "below_zero", "above_zero", "p_adjusted", "verdict_adjusted")
# The rows of one line of the figure: the family of a per-setting Holm correction, and the
# unit of the test over the range.
LINE_KEYS = ["net", "reference", "side", "line_key", "line"]


def contrast_pairs(counterparts: Mapping[str, str | None]) -> list[tuple[str, str]]:
    """The paper's controlled nets (mcNG1, mcNG2) with the plain net each is compared with
    (:func:`mcng.pipeline.config.plain_counterparts`), those the run trains."""
    return [(net, reference) for net in NET_ORDER
            if (reference := counterparts.get(net)) is not None]


def seed_differences(by_seed: pd.DataFrame, net: str, reference: str,
                     side: str) -> pd.Series:
    """Per seed (its index), ``net``'s collision rate less ``reference``'s from ``side``, on the
    seeds both have (rows of a ``behaviour_by_seed`` table)."""
    rows = by_seed.loc[by_seed["side"] == side]
    rates = rows.pivot_table(index="seed", columns="net", values="collision_rate")
    missing = [name for name in (net, reference) if name not in rates]
    if missing:
        raise ValueError(f"no collision rate of {missing[0]!r} from the {side} start")
    return (rates[net] - rates[reference]).dropna()


def seed_difference_table(by_seed: Mapping[str, pd.DataFrame],
                          coordinates: Mapping[str, Sequence[tuple[str, float]]],
                          pairs: Sequence[tuple[str, str]],
                          sides: Sequence[str] = SIDES) -> pd.DataFrame:
    """One row per variant, pair, side and seed: the net's collision rate less the
    reference's (:func:`seed_differences`), with the variant's grid coordinates.

    ``by_seed`` maps each variant to its ``behaviour_by_seed`` table; ``coordinates`` each
    variant to its two grid values as ``(key, value)`` pairs, the figure's x first.
    """
    if not pairs:
        raise ValueError("no controlled net with a plain counterpart to contrast")
    rows = []
    for variant, table in by_seed.items():
        (x_key, x), (line_key, line) = coordinates[variant]
        for net, reference in pairs:
            for side in sides:
                for seed, difference in seed_differences(table, net, reference, side).items():
                    rows.append({"variant": variant, "x_key": x_key, "x": float(x),
                                 "line_key": line_key, "line": float(line), "side": side,
                                 "net": net, "reference": reference, "seed": seed,
                                 "difference": float(difference)})
    return pd.DataFrame(rows, columns=["variant", "x_key", "x", "line_key", "line", "side",
                                       "net", "reference", "seed", "difference"])


def _judged(p_value: float, low: float, high: float, confidence: float) -> str:
    """The verdict of "the net collides less" (difference below 0) at ``p_value``."""
    return verdict(p_value, low, high, 0.0, "less", 0.0, confidence)


def _holm_within(table: pd.DataFrame, column: str, keys: Sequence[str]) -> np.ndarray:
    """``table[column]`` Holm-adjusted within each group of rows sharing ``keys``."""
    return (table.groupby(list(keys), sort=False)[column]
            .transform(lambda p: holm_adjusted(p.to_numpy(float))).to_numpy(float))


def contrast_table(by_seed: Mapping[str, pd.DataFrame], differences: pd.DataFrame,
                   pairs: Sequence[tuple[str, str]], sides: Sequence[str] = SIDES,
                   confidence: float = 0.95, n_bootstrap: int = 2000) -> pd.DataFrame:
    """One row per variant, side and pair: the mean over seeds of the paired difference in
    collision rate (net less reference), its interval and the one-sided p-value of "the net
    collides less", whether the interval lies below or above zero, and the p-value and verdict
    after Holm's correction over the row's line (:data:`LINE_KEYS`).

    ``differences`` is the :func:`seed_difference_table` of ``by_seed`` (each variant's
    ``behaviour_by_seed`` table, read here for each net's mean rate), ``pairs`` and ``sides``;
    the range tests read the same (:func:`contrast_ranges`).  Rows are ordered by pair, side,
    line (in the grid's order) and x.
    """
    rows = []
    for (variant, net, reference, side), group in differences.groupby(
            ["variant", "net", "reference", "side"], sort=False):
        test = seed_test(group["difference"].to_numpy(float), 0.0, "less",
                         confidence=confidence, n_bootstrap=n_bootstrap)
        table = by_seed[variant]
        means = table.loc[table["side"] == side].groupby("net")["collision_rate"].mean()
        first = group.iloc[0]
        rows.append({"variant": variant, "x_key": first["x_key"], "x": first["x"],
                     "line_key": first["line_key"], "line": first["line"], "side": side,
                     "net": net, "reference": reference, "n_seeds": test.n,
                     "net_rate": float(means[net]), "reference_rate": float(means[reference]),
                     "difference": test.effect, "low": test.low, "high": test.high,
                     "p_value": test.p_value, "verdict": test.verdict,
                     "below_zero": bool(test.high < 0.0), "above_zero": bool(test.low > 0.0)})
    table = pd.DataFrame(rows, columns=list(COLUMNS[:-2]))
    order = {pair: i for i, pair in enumerate(pairs)}
    ranks = {"_pair": [order[pair] for pair in zip(table["net"], table["reference"],
                                                   strict=True)],
             "_side": table["side"].map({side: i for i, side in enumerate(sides)}),
             "_line": table["line"].map({line: i for i, line
                                         in enumerate(dict.fromkeys(table["line"]))})}
    table = (table.assign(**ranks).sort_values([*ranks, "x"], kind="stable")
             .drop(columns=list(ranks)).reset_index(drop=True))
    table["p_adjusted"] = _holm_within(table, "p_value", LINE_KEYS)
    table["verdict_adjusted"] = [_judged(p, low, high, confidence) for p, low, high in
                                 zip(table["p_adjusted"], table["low"], table["high"],
                                     strict=True)]
    return table


def _values_text(values: Sequence[float]) -> str:
    """1, 2, 3, 5 as "1–3, 5" (runs of consecutive integers joined); others listed."""
    numbers = sorted(values)
    if not all(float(v).is_integer() for v in numbers):
        return ", ".join(f"{v:g}" for v in numbers)
    runs: list[list[int]] = []
    for value in (int(v) for v in numbers):
        if runs and value == runs[-1][-1] + 1:
            runs[-1].append(value)
        else:
            runs.append([value])
    return ", ".join(str(run[0]) if len(run) == 1 else f"{run[0]}–{run[-1]}" for run in runs)


def range_tests(differences: pd.DataFrame, confidence: float = 0.95,
                n_bootstrap: int = 2000) -> pd.DataFrame:
    """Per line (:data:`LINE_KEYS`) of a :func:`seed_difference_table`: the test of "the net
    collides less over the whole range of x", on each seed's difference averaged over every x of
    the line (seeds missing an x are left out), Holm-adjusted over all the lines.

    Columns: the line's keys, ``range_x`` (the x values, as text), ``range_seeds``,
    ``range_difference``, ``range_low``, ``range_high``, ``range_p_value``,
    ``range_p_adjusted`` and ``range_verdict`` (judged at the adjusted p-value).
    """
    rows = []
    for keys, group in differences.groupby(LINE_KEYS, sort=False):
        per_seed = group.pivot_table(index="seed", columns="x", values="difference").dropna()
        test = seed_test(per_seed.mean(axis=1).to_numpy(float), 0.0, "less",
                         confidence=confidence, n_bootstrap=n_bootstrap)
        rows.append({**dict(zip(LINE_KEYS, keys, strict=True)),
                     "range_x": _values_text(per_seed.columns.tolist()),
                     "range_seeds": test.n, "range_difference": test.effect,
                     "range_low": test.low, "range_high": test.high,
                     "range_p_value": test.p_value})
    tests = pd.DataFrame(rows)
    tests["range_p_adjusted"] = holm_adjusted(tests["range_p_value"].to_numpy(float))
    tests["range_verdict"] = [_judged(p, low, high, confidence) for p, low, high in
                              zip(tests["range_p_adjusted"], tests["range_low"],
                                  tests["range_high"], strict=True)]
    return tests


def _range_sentence(test: pd.Series, n_lines: int) -> str:
    return (f"averaged over {test['range_x']}, {test['range_difference']:+.3f} "
            f"[{test['range_low']:+.3f}, {test['range_high']:+.3f}], p = "
            f"{test['range_p_value']:.3g}, Holm-adjusted over the {n_lines} lines "
            f"{test['range_p_adjusted']:.3g}: {test['range_verdict']}")


def contrast_ranges(table: pd.DataFrame, differences: pd.DataFrame, confidence: float = 0.95,
                    n_bootstrap: int = 2000) -> pd.DataFrame:
    """Per line of :func:`contrast_table` (pair, side and line value): the x values at which
    the difference is below zero with its interval excluding zero (``holds_at``; the net
    collides less), those at which it is above zero so (``reversed_at``), those supported
    after Holm's correction over the line (``supported_adjusted_at``), the test over the whole
    range (:func:`range_tests`, on ``differences``, the :func:`seed_difference_table` the table
    was computed from), and a sentence saying so."""
    tests = range_tests(differences, confidence, n_bootstrap).set_index(LINE_KEYS)
    rows = []
    for keys, group in table.groupby(LINE_KEYS, sort=False):
        net, reference, side, line_key, line = keys
        x_key = group["x_key"].iloc[0]
        holds = group.loc[group["below_zero"].astype(bool), "x"].tolist()
        reverse = group.loc[group["above_zero"].astype(bool), "x"].tolist()
        adjusted = group.loc[group["verdict_adjusted"] == SUPPORTED, "x"].tolist()
        name = f"{net_label(net)} − {net_label(reference)}, {side} start, {line_key} = {line:g}"
        if holds:
            sentence = (f"{name}: below zero, its interval excluding zero, at {x_key} "
                        f"{_values_text(holds)} ({len(holds)} of {len(group)})")
        else:
            sentence = (f"{name}: at no {x_key} of the {len(group)} is it below zero with its "
                        "interval excluding zero")
        if reverse:
            sentence += (f"; above zero (more collisions), its interval excluding zero, at "
                         f"{_values_text(reverse)}")
        sentence += (f"; supported at a single {x_key} after Holm's correction over the "
                     f"{len(group)}: {_values_text(adjusted) if adjusted else 'none'}")
        test = tests.loc[keys]
        rows.append({"net": net, "reference": reference, "side": side, "line_key": line_key,
                     "line": line, "x_key": x_key, "n_points": len(group),
                     "holds_at": _values_text(holds) if holds else np.nan,
                     "n_holds": len(holds),
                     "reversed_at": _values_text(reverse) if reverse else np.nan,
                     "supported_adjusted_at": _values_text(adjusted) if adjusted else np.nan,
                     **test.to_dict(),
                     "summary": f"{sentence}; {_range_sentence(test, len(tests))}."})
    return pd.DataFrame(rows)
