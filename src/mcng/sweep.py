"""The neuron-count sweep: entropy and collision rate against the number of neurons.

The paper blames mcNG2's collisions on "too few neurons" (section 5.2).  The sweep trains
every net with several numbers of neurons N and reports, per base net and N, the winner
entropy over seeds and the collision rate over all trials with its Wilson interval; the answer
to the paper's question is read off the table by :func:`sweep_answer`.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from mcng.behaviour import wilson_interval

SWEEP_COLUMNS = ["net", "n_units", "sweep_net", "n_seeds", "entropy_mean", "entropy_sd",
                 "h_max", "entropy_fraction", "n_trials", "collisions", "collision_rate",
                 "collision_low", "collision_high", "goal_rate"]


def sweep_table(entropy_by_seed: pd.DataFrame, trial_metrics: pd.DataFrame,
                base_nets: Mapping[str, str]) -> pd.DataFrame:
    """One row per base net and number of neurons.

    ``base_nets`` maps every trained net (``mcng2_n80``) to the net it is a size variant of
    (``mcng2``); ``entropy_by_seed`` and ``trial_metrics`` are the pipeline's tables.
    """
    rows = []
    for sweep_net, net in base_nets.items():
        entropy = entropy_by_seed[entropy_by_seed["net"] == sweep_net]
        trials = trial_metrics[trial_metrics["net"] == sweep_net]
        if entropy.empty or trials.empty:
            raise ValueError(f"no entropy or trials for net {sweep_net!r}")
        n_units = int(entropy["n_units"].iloc[0])
        collisions = int(trials["collided"].astype(bool).sum())
        low, high = wilson_interval(collisions, len(trials))
        h_max = float(np.log(n_units))
        rows.append({
            "net": net, "n_units": n_units, "sweep_net": sweep_net,
            "n_seeds": len(entropy), "entropy_mean": entropy["entropy"].mean(),
            "entropy_sd": entropy["entropy"].std(ddof=1) if len(entropy) > 1 else np.nan,
            "h_max": h_max, "entropy_fraction": entropy["entropy"].mean() / h_max,
            "n_trials": len(trials), "collisions": collisions,
            "collision_rate": collisions / len(trials), "collision_low": low,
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


def sweep_answer(table: pd.DataFrame, net: str = "mcng2", paper_n_units: int = 30,
                 confidence: float = 0.95) -> str:
    """A sentence answering: does ``net`` collide less with more neurons?

    The answer rests on the trend over all sizes, a Cochran–Armitage test of the collision
    rate against log N (one-sided at level (1 - confidence) / 2 in either direction); the
    comparison of the largest N with the paper's N (Fisher's exact test, one-sided) is reported
    beside it.  Trials of one seed share their trained maps, so the p-values treat trials as
    independent given the maps.
    """
    from scipy import stats  # here, not at the top: 0.8 s, and most importers never test
    rows = table[table["net"] == net].sort_values("n_units")
    if len(rows) < 3 or paper_n_units not in set(rows["n_units"]):
        return (f"The sweep has too few sizes of {net} (or not N = {paper_n_units}) to answer "
                "the paper's question.")
    paper = rows[rows["n_units"] == paper_n_units].iloc[0]
    largest = rows.iloc[-1]
    z, p_decreasing = cochran_armitage(rows["collisions"], rows["n_trials"],
                                       np.log(rows["n_units"].to_numpy(float)))
    contingency = [[largest["collisions"], largest["n_trials"] - largest["collisions"]],
                   [paper["collisions"], paper["n_trials"] - paper["collisions"]]]
    p_pair = stats.fisher_exact(contingency, alternative="less").pvalue
    alpha = (1.0 - confidence) / 2.0
    rates = ", ".join(f"{r:.2f}" for r in rows["collision_rate"])
    sizes = ", ".join(str(int(n)) for n in rows["n_units"])
    detail = (f"collision rates {rates} for N = {sizes} (Cochran–Armitage trend against log N: "
              f"z = {z:.2f}); N = {int(largest['n_units'])} against N = {paper_n_units}: "
              f"{largest['collision_rate']:.2f} vs {paper['collision_rate']:.2f}, one-sided "
              f"Fisher p = {p_pair:.2g}")
    if p_decreasing < alpha:
        return f"Yes: {net} collides less the more neurons it has — {detail}."
    if 1.0 - p_decreasing < alpha:
        return f"No, the opposite: {net} collides more the more neurons it has — {detail}."
    return (f"No: the collision rate of {net} shows no trend with the number of neurons — "
            f"{detail}.")
