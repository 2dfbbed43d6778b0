"""The contrast over the planner: does a controlled map collide less than the plain one, and
over which of the planner's settings?

The paper's application claim is a difference between nets (mcNG1 passes where NG collides),
and our planner has settings the paper does not fix (the anticipation depth, the collision
penalty).  So the claim is judged as a curve: on a grid of planner settings (the sensitivity
run's ``sensitivity.grid``), per start side and setting, the seed-paired difference in
collision rate of each controlled net and its plain counterpart, with its interval over seeds
(:func:`contrast_table`; the interval and the one-sided test are :func:`mcng.experiment.
seedstats.seed_test`'s, as every behavioural verdict's).  :func:`contrast_ranges` says per
difference, side and line where the difference is below zero with its interval excluding zero,
the range of the planner over which the claim holds, and where it is above zero with its
interval excluding zero (the controlled net collides more).

The seed is the unit: a seed's nets share their start poses and noise seeds, so the difference
is taken within a seed, then averaged.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from mcng.experiment.net_names import NET_ORDER, net_label
from mcng.experiment.seedstats import seed_test

# The starts the claim is about (the paper's Figure 3).
SIDES = ("left", "right")
COLUMNS = ("variant", "x_key", "x", "line_key", "line", "side", "net", "reference", "n_seeds",
           "net_rate", "reference_rate", "difference", "low", "high", "p_value", "verdict",
           "below_zero", "above_zero")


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


def contrast_table(by_seed: Mapping[str, pd.DataFrame],
                   coordinates: Mapping[str, Sequence[tuple[str, float]]],
                   pairs: Sequence[tuple[str, str]], sides: Sequence[str] = SIDES,
                   confidence: float = 0.95, n_bootstrap: int = 2000) -> pd.DataFrame:
    """One row per variant, side and pair: the mean over seeds of the paired difference in
    collision rate (net less reference), its interval and the one-sided p-value of "the net
    collides less", and whether the interval lies below or above zero.

    ``by_seed`` maps each variant to its ``behaviour_by_seed`` table; ``coordinates`` each
    variant to its two grid values as ``(key, value)`` pairs, the figure's x first.  Rows are
    ordered by pair, side, line (in the grid's order) and x.
    """
    if not pairs:
        raise ValueError("no controlled net with a plain counterpart to contrast")
    rows = []
    for variant, table in by_seed.items():
        (x_key, x), (line_key, line) = coordinates[variant]
        for net, reference in pairs:
            for side in sides:
                differences = seed_differences(table, net, reference, side)
                test = seed_test(differences.to_numpy(float), 0.0, "less",
                                 confidence=confidence, n_bootstrap=n_bootstrap)
                rates = table.loc[table["side"] == side].groupby("net")["collision_rate"]
                means = rates.mean()
                rows.append({"variant": variant, "x_key": x_key, "x": float(x),
                             "line_key": line_key, "line": float(line), "side": side,
                             "net": net, "reference": reference, "n_seeds": test.n,
                             "net_rate": float(means[net]),
                             "reference_rate": float(means[reference]),
                             "difference": test.effect, "low": test.low, "high": test.high,
                             "p_value": test.p_value, "verdict": test.verdict,
                             "below_zero": bool(test.high < 0.0),
                             "above_zero": bool(test.low > 0.0)})
    table = pd.DataFrame(rows, columns=list(COLUMNS))
    order = {pair: i for i, pair in enumerate(pairs)}
    ranks = {"_pair": [order[pair] for pair in zip(table["net"], table["reference"],
                                                   strict=True)],
             "_side": table["side"].map({side: i for i, side in enumerate(sides)}),
             "_line": table["line"].map({line: i for i, line
                                         in enumerate(dict.fromkeys(table["line"]))})}
    return (table.assign(**ranks).sort_values([*ranks, "x"], kind="stable")
            .drop(columns=list(ranks)).reset_index(drop=True))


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


def contrast_ranges(table: pd.DataFrame) -> pd.DataFrame:
    """Per pair, side and line of :func:`contrast_table`: the x values at which the difference
    is below zero with its interval excluding zero (``holds_at``; the net collides less), those
    at which it is above zero so (``reversed_at``), and a sentence saying so."""
    rows = []
    keys = ["net", "reference", "side", "line_key", "line"]
    for (net, reference, side, line_key, line), group in table.groupby(keys, sort=False):
        x_key = group["x_key"].iloc[0]
        holds = group.loc[group["below_zero"].astype(bool), "x"].tolist()
        reverse = group.loc[group["above_zero"].astype(bool), "x"].tolist()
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
        rows.append({"net": net, "reference": reference, "side": side, "line_key": line_key,
                     "line": line, "x_key": x_key, "n_points": len(group),
                     "holds_at": _values_text(holds) if holds else np.nan,
                     "n_holds": len(holds),
                     "reversed_at": _values_text(reverse) if reverse else np.nan,
                     "summary": sentence + "."})
    return pd.DataFrame(rows)
