"""The neuron-count sweep: entropy and collision rate against the number of neurons.

The paper blames mcNG2's collisions on "too few neurons" (section 5.2).  The sweep trains
every net with several numbers of neurons N and reports, per base net and N, the winner
entropy over seeds and the collision rate of the trials from the two nominal sides: the mean of
the per-seed rates with a bootstrap interval over seeds, the unit of replication, as the
behaviour table's.  The answer to the paper's question, :func:`sweep_verdict`, treats the seed
as the unit: per seed, the slope of the collision rate against log2 N (the change per doubling
of the neurons), tested over seeds like every behavioural claim (:mod:`mcng.experiment.seedstats`).
 "No"
needs the interval of the mean slope to exclude a decrease of ``margin`` per doubling.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from mcng.experiment.seedstats import bootstrap_mean_interval, seed_test
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE

# The smallest decrease of the collision rate per doubling of N that would matter: 0.05, i.e.
# 0.15 from 10 to 80 neurons.
SWEEP_MARGIN = 0.05

SWEEP_COLUMNS = ["net", "n_units", "sweep_net", "n_seeds", "entropy_mean", "entropy_sd",
                 "h_max", "entropy_fraction", "n_trials", "collisions", "collision_rate",
                 "collision_low", "collision_high", "goal_rate"]


def sweep_table(entropy_by_seed: pd.DataFrame, trial_metrics: pd.DataFrame,
                base_nets: Mapping[str, str], confidence: float = 0.95,
                n_bootstrap: int = 2000, seed: int = 0) -> pd.DataFrame:
    """One row per base net and number of neurons.

    ``base_nets`` maps every trained net (``mcng2_n80``) to the net it is a size variant of
    (``mcng2``); ``entropy_by_seed`` and ``trial_metrics`` are the pipeline's tables.  The
    collision rate is the mean of the per-seed rates, its interval a bootstrap over seeds
    drawn from ``default_rng(seed)``; ``collisions`` and ``n_trials`` are pooled counts.
    """
    rows = []
    for sweep_net, net in base_nets.items():
        entropy = entropy_by_seed[entropy_by_seed["net"] == sweep_net]
        trials = _nominal_sides(trial_metrics)
        trials = trials[trials["net"] == sweep_net]
        if entropy.empty or trials.empty:
            raise ValueError(f"no entropy or trials for net {sweep_net!r}")
        n_units = int(entropy["n_units"].iloc[0])
        collisions = int(trials["collided"].astype(bool).sum())
        rates = trials.groupby("seed")["collided"].mean().to_numpy(float)
        low, high = bootstrap_mean_interval(rates, confidence, n_bootstrap,
                                            np.random.default_rng(seed))
        h_max = float(np.log(n_units))
        rows.append({
            "net": net, "n_units": n_units, "sweep_net": sweep_net,
            "n_seeds": len(entropy), "entropy_mean": entropy["entropy"].mean(),
            "entropy_sd": entropy["entropy"].std(ddof=1) if len(entropy) > 1 else np.nan,
            "h_max": h_max, "entropy_fraction": entropy["entropy"].mean() / h_max,
            "n_trials": len(trials), "collisions": collisions,
            "collision_rate": float(rates.mean()), "collision_low": low,
            "collision_high": high,
            "goal_rate": float(trials["reached_goal"].astype(bool).mean()),
        })
    frame = pd.DataFrame(rows, columns=SWEEP_COLUMNS)
    order = {net: i for i, net in enumerate(dict.fromkeys(base_nets.values()))}
    return frame.sort_values(["net", "n_units"], key=lambda s: s.map(order) if s.name == "net"
                             else s, kind="stable").reset_index(drop=True)


def cochran_armitage(collisions: np.ndarray, trials: np.ndarray,
                     scores: np.ndarray) -> tuple[float, float]:
    """Cochran–Armitage test for a trend in proportions over ordered groups.

    Returns (z, one-sided p for a *decreasing* proportion with the score).
    """
    from scipy import stats  # here, not at the top: 0.8 s, and most importers never test
    x, n, s = (np.asarray(a, dtype=float) for a in (collisions, trials, scores))
    p_bar = x.sum() / n.sum()
    statistic = (s * (x - n * p_bar)).sum()
    variance = p_bar * (1 - p_bar) * ((n * s**2).sum() - (n * s).sum() ** 2 / n.sum())
    if variance <= 0:
        return 0.0, 0.5
    z = statistic / np.sqrt(variance)
    return float(z), float(stats.norm.cdf(z))


def _nominal_sides(metrics: pd.DataFrame) -> pd.DataFrame:
    # The runs from the left and right starts; safe-start trials are a different situation.
    if "side" not in metrics:
        return metrics
    return metrics[metrics["side"].isin(["left", "right"])]


def sweep_verdict(table: pd.DataFrame, trial_metrics: pd.DataFrame, net: str = "mcng2",
                  paper_n_units: int = 30, margin: float = SWEEP_MARGIN,
                  confidence: float = 0.95, n_bootstrap: int = 2000) -> dict:
    """The verdict row on "``net`` collides less with more neurons" (mcng.experiment.verdicts
    columns).

    Per seed, the least-squares slope of the collision rate against log2 N over the sizes of
    ``table``; the claim is a negative mean slope.  The pooled Cochran–Armitage trend and the
    largest N against ``paper_n_units`` (Fisher) are reported beside it, pooled over trials.
    """
    from scipy import stats  # here, not at the top: 0.8 s, and most importers never test
    rows = table[table["net"] == net].sort_values("n_units")
    base = {"id": f"{net}_fewer_collisions_with_more_neurons", "section": "5.2",
            "claim": f"{net}'s collisions are caused by too few neurons: with more neurons it "
                     "should collide less.", "paper": "too few neurons (no data)",
            "group": f"{net}, N = " + ", ".join(str(int(n)) for n in rows["n_units"]),
            "reference": "slope 0", "unit": "seed"}
    if len(rows) < 3 or paper_n_units not in set(rows["n_units"]):
        return {**base, "test": "", "unit_count": 0, "verdict": UNDECIDABLE,
                "observed": f"The sweep has too few sizes of {net} (or not N = "
                f"{paper_n_units}) to answer the paper's question."}
    sizes = dict(zip(rows["sweep_net"], rows["n_units"], strict=True))
    trials = _nominal_sides(trial_metrics)
    trials = trials[trials["net"].isin(list(sizes))]
    rates = (trials.assign(n_units=trials["net"].map(sizes))
             .groupby(["seed", "n_units"])["collided"].mean().unstack("n_units"))
    rates = rates.dropna()
    log_n = np.log2(rates.columns.to_numpy(float))
    slopes = np.array([np.polyfit(log_n, r.to_numpy(float), 1)[0] for _, r in rates.iterrows()])
    result = seed_test(slopes, 0.0, "less", margin, confidence, n_bootstrap)
    paper, largest = rows[rows["n_units"] == paper_n_units].iloc[0], rows.iloc[-1]
    z, _ = cochran_armitage(rows["collisions"], rows["n_trials"],
                            np.log(rows["n_units"].to_numpy(float)))
    contingency = [[largest["collisions"], largest["n_trials"] - largest["collisions"]],
                   [paper["collisions"], paper["n_trials"] - paper["collisions"]]]
    p_pair = stats.fisher_exact(contingency, alternative="less").pvalue
    detail = (f"collision rates {', '.join(f'{r:.2f}' for r in rows['collision_rate'])} for "
              f"N = {', '.join(str(int(n)) for n in rows['n_units'])}; per-seed slope "
              f"{result.effect:+.3f} per doubling of N [{result.low:+.3f}, {result.high:+.3f}] "
              f"over {result.n} seeds (sign-flip p = {result.p_value:.2g}); pooled over trials "
              f"Cochran–Armitage z = {z:.2f}, N = {int(largest['n_units'])} against N = "
              f"{paper_n_units}: {largest['collisions'] / largest['n_trials']:.2f} vs "
              f"{paper['collisions'] / paper['n_trials']:.2f}, one-sided Fisher p = {p_pair:.2g}")
    if result.verdict == SUPPORTED:
        answer = f"Yes: {net} collides less the more neurons it has — {detail}."
    elif result.verdict == NOT_SUPPORTED:
        answer = (f"No: {net} does not collide less with more neurons (the interval excludes "
                  f"a decrease of {margin:g} per doubling) — {detail}.")
    else:
        answer = f"Not decidable at this sample size — {detail}."
    return {**base, "test": "per-seed slope of the collision rate against log2 N: exact "
            f"sign-flip test over seeds, one-sided; bootstrap interval; margin {margin:g} per "
            "doubling", "unit_count": result.n, "observed": answer,
            "effect": result.effect, "effect_low": result.low, "effect_high": result.high,
            "p_value": result.p_value, "verdict": result.verdict}
