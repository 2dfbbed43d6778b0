"""The entropy tables: the paper's Table 1, regenerated over seeds.

Winner probabilities are the relative winner counts of each trained net on all sensory vectors
of its seed's random walk (the set the net was trained on, see the ``train_gas`` stage).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
import pandas as pd

from mcng.learning.entropy import winner_entropy
from mcng.learning.kinds import NET_KINDS

ENTROPY_BY_SEED_COLUMNS = ["seed", "net", "n_units", "steps", "control", "lambda_final", "m",
                           "d_gp", "entropy", "h_max", "capped_fraction", "rate_ratio"]
# The paper's values stand beside the nets that run the paper's rule.
PAPER_RULE = "literal"


def entropy_by_seed(records: Iterable[Mapping[str, Any]]) -> pd.DataFrame:
    """One row per seed and net.

    Each record holds ``seed``, ``net`` and the arrays of the net's ``gas_{net}.npz``
    (``winner_counts``, ``control``, ``m``, ``d_eff``, ``n_units``, ``steps``,
    ``lambda_final``, ``capped_fraction``, ``rate_ratio``).
    """
    rows = []
    for record in records:
        n_units = int(record["n_units"])
        rows.append({
            "seed": int(record["seed"]),
            "net": str(record["net"]),
            "n_units": n_units,
            "steps": int(record["steps"]),
            "control": str(record["control"]),
            "lambda_final": float(record["lambda_final"]),
            "m": float(record["m"]),
            "d_gp": float(record["d_eff"]),
            "entropy": winner_entropy(record["winner_counts"], n_units, kind="counts"),
            "h_max": float(np.log(n_units)),
            "capped_fraction": float(record["capped_fraction"]),
            "rate_ratio": float(record["rate_ratio"]),
        })
    frame = pd.DataFrame(rows, columns=ENTROPY_BY_SEED_COLUMNS)
    return frame.sort_values(["net", "seed"], kind="stable").reset_index(drop=True)


def _summary(frame: pd.DataFrame) -> dict[str, Any]:
    entropy = frame["entropy"]
    return {"mean": entropy.mean(), "sd": entropy.std(ddof=1) if len(entropy) > 1 else np.nan,
            "min": entropy.min(), "max": entropy.max()}


def _paper_value(paper: pd.DataFrame, n_units: int, steps: int, column: str) -> float:
    match = paper[(paper["n_units"] == n_units) & (paper["steps"] == steps)]
    return float(match[column].iloc[0]) if len(match) else np.nan


def _plain_partner(plain: pd.DataFrame, n_units: int, steps: int) -> str:
    """The plain net a controlled one is compared with: same size, the nearest steps."""
    same_size = plain[plain["n_units"] == n_units]
    if same_size.empty:
        return ""
    distance = (same_size["steps"] - steps).abs()
    return str(same_size.loc[distance.idxmin(), "net"])


def entropy_table(by_seed: pd.DataFrame, paper: pd.DataFrame) -> pd.DataFrame:
    """Table 1: one row per controlled net, beside the plain net of the same size.

    Columns: neurons and steps; the plain net of equal neurons and steps and its entropy (mean
    and sd over seeds; empty, as in the paper, when no plain net has these steps); the
    controlled net's rule, final neighbourhood range and entropy (mean, sd, min, max); H_max =
    ln N; the paper's values for the same neurons and steps, on the rows of the paper's rule
    only; the mean fraction of capped steps; and, against the plain net of equal size with the
    nearest steps (``compared_with``), the number of seeds in which the controlled entropy is
    the higher.
    """
    rows = []
    # Table 1's rows are the magnification-controlled nets (no utility net), beside the plain.
    kinds = by_seed["control"].map(NET_KINDS)
    controlled = by_seed[kinds.map(lambda kind: kind.magnification).astype(bool)]
    plain = by_seed[kinds.map(lambda kind: kind.plain).astype(bool)]
    for (net, n_units, steps), group in controlled.groupby(["net", "n_units", "steps"],
                                                           sort=False):
        partner_net = _plain_partner(plain, n_units, steps)
        partner = plain[plain["net"] == partner_net]
        same_steps = partner[partner["steps"] == steps]
        ng = _summary(same_steps) if len(same_steps) else {}
        mc = _summary(group)
        paper_rule = group["control"].iloc[0] == PAPER_RULE
        paired = group.merge(partner, on="seed", suffixes=("_mc", "_ng"))
        rows.append({
            "n_units": n_units,
            "steps": steps,
            "net_ng": partner_net if len(same_steps) else "",
            "entropy_ng_mean": ng.get("mean", np.nan),
            "entropy_ng_sd": ng.get("sd", np.nan),
            "net_controlled": net,
            "control": group["control"].iloc[0],
            "lambda_final": group["lambda_final"].iloc[0],
            "m_mean": group["m"].mean(),
            "entropy_controlled_mean": mc["mean"],
            "entropy_controlled_sd": mc["sd"],
            "entropy_controlled_min": mc["min"],
            "entropy_controlled_max": mc["max"],
            "h_max": float(np.log(n_units)),
            "paper_entropy_ng": _paper_value(paper, n_units, steps, "entropy_ng"),
            "paper_entropy_controlled": (_paper_value(paper, n_units, steps,
                                                      "entropy_controlled")
                                         if paper_rule else np.nan),
            "capped_fraction_mean": group["capped_fraction"].mean(),
            "n_seeds": len(group),
            "compared_with": partner_net,
            "seeds_controlled_above": int((paired["entropy_mc"] > paired["entropy_ng"]).sum()),
        })
    return pd.DataFrame(rows).sort_values(["n_units", "steps", "net_controlled"],
                                          kind="stable").reset_index(drop=True)


def entropy_verdicts(by_seed: pd.DataFrame, table: pd.DataFrame,
                     confidence: float = 0.95) -> list[dict[str, Any]]:
    """Table 1's claim, per controlled net: magnification control raises the winner entropy.

    Rows in the columns of :data:`mcng.experiment.verdicts.VERDICT_COLUMNS`.  The unit is the seed:
    the per-seed difference controlled minus plain (the two share initial prototypes and input
    order, a paired design), tested with the exact sign-flip test over seeds.
    """
    from mcng.experiment.multiplicity import holm_adjusted
    from mcng.experiment.seedstats import INTERVAL, seed_test

    rows, results = [], []
    for row in table.itertuples(index=False):
        if not row.compared_with:
            continue
        paired = by_seed[by_seed["net"] == row.net_controlled].merge(
            by_seed[by_seed["net"] == row.compared_with], on="seed", suffixes=("_mc", "_ng"))
        result = seed_test((paired["entropy_mc"] - paired["entropy_ng"]).to_numpy(), 0.0,
                           "greater", 0.0, confidence)
        results.append(result)
        rows.append({
            "id": f"entropy_{row.net_controlled}_above_{row.compared_with}", "section": "Table 1",
            "claim": f"Magnification control raises the winner entropy ({row.net_controlled}, "
                     f"{row.control} rule, λ_f = {row.lambda_final:g}, {row.n_units} neurons, "
                     f"{row.steps} steps, against {row.compared_with}).",
            # The paper's values stand beside its own (literal) rule only.
            "paper": (f"{row.paper_entropy_controlled:.4f} vs NG {row.paper_entropy_ng:.4f}; "
                      f"H_max {row.h_max:.4f}" if pd.notna(row.paper_entropy_controlled)
                      else f"no value for the {row.control} rule; H_max {row.h_max:.4f}"),
            "test": "per-seed entropy difference (paired: same initial prototypes and inputs): "
                    f"exact sign-flip test over seeds, one-sided; {INTERVAL}",
            "unit": "seed", "unit_count": result.n,
            "group": row.net_controlled, "reference": row.compared_with,
            "observed": f"higher in {row.seeds_controlled_above} of {row.n_seeds} seeds; "
                        f"controlled {row.entropy_controlled_mean:.4f}, m = {row.m_mean:.3f}",
            "effect": result.effect, "effect_low": result.low, "effect_high": result.high,
            "p_value": result.p_value,
        })
    # Table 1's claims are one family of their own (a question about the map, not the
    # behaviour): Holm over them, the verdict on the adjusted p-value.
    adjusted = holm_adjusted([r.p_value for r in results])
    for row, result, p_adjusted in zip(rows, results, adjusted, strict=True):
        row.update({"family": "entropy", "p_adjusted": float(p_adjusted),
                    "verdict": result.judged_at(float(p_adjusted))})
    return rows
