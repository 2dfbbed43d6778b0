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
from scipy import stats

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


def sweep_answer(table: pd.DataFrame, net: str = "mcng2", paper_n_units: int = 30,
                 confidence: float = 0.95) -> str:
    """A sentence answering: does ``net`` collide less with more neurons than the paper's N?

    Compares the collision rate at the paper's N with the largest N of the sweep by Fisher's
    exact test (one-sided, fewer collisions with more neurons) and states the trend over N
    (Spearman's rank correlation of collision rate with N).
    """
    rows = table[table["net"] == net].sort_values("n_units")
    if len(rows) < 2 or paper_n_units not in set(rows["n_units"]):
        return (f"The sweep has too few sizes of {net} (or not N = {paper_n_units}) to answer "
                "the paper's question.")
    paper = rows[rows["n_units"] == paper_n_units].iloc[0]
    largest = rows.iloc[-1]
    if largest["n_units"] <= paper_n_units:
        return f"The sweep has no {net} larger than N = {paper_n_units}."
    contingency = [[largest["collisions"], largest["n_trials"] - largest["collisions"]],
                   [paper["collisions"], paper["n_trials"] - paper["collisions"]]]
    p_value = stats.fisher_exact(contingency, alternative="less").pvalue
    rho = stats.spearmanr(rows["n_units"], rows["collision_rate"]).statistic
    alpha = (1.0 - confidence) / 2.0

    def rate(row: pd.Series) -> str:
        return (f"{row['collision_rate']:.2f} [{row['collision_low']:.2f}, "
                f"{row['collision_high']:.2f}] (N = {int(row['n_units'])}, "
                f"{int(row['n_trials'])} trials)")

    if p_value < alpha:
        verdict = (f"Yes: more neurons make {net} collide less — collision rate {rate(largest)}"
                   f" against {rate(paper)}, one-sided Fisher p = {p_value:.2g}")
    elif largest["collision_low"] > paper["collision_high"]:
        verdict = (f"No, the opposite: {net} collides more with more neurons — {rate(largest)}"
                   f" against {rate(paper)}")
    else:
        verdict = (f"No: more neurons do not make {net} collide measurably less — "
                   f"{rate(largest)} against {rate(paper)}, one-sided Fisher p = {p_value:.2g}")
    trend = "" if np.isnan(rho) else f"; Spearman's rho of collision rate with N = {rho:.2f}"
    return verdict + trend + "."
