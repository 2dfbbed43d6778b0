"""The map of the literal control rule's constants: eq. 4.9 over eps0, eps_max and λ_f.

The paper writes ε₀ as a constant and gives neither its value nor a cap on the local rate; ours
are ``gas.eps0`` (ε₀(t) = eps0 · ε(t) / B₀^m) and ``gas.eps_max``.  The map
(``config/constants.yaml``, one variant per combination of its values) measures, at each
point, what the constants decide:

* on the theory check's known densities (:mod:`mcng.experiment.magnification`), under the
  literal rule: α' against α(m+1), the winner entropy, the fraction of steps at the cap and
  the replicates whose prototypes left the data (:func:`constants_theory`);
* on the robot's data over the run's seeds, for the literal nets: the winner entropy beside the
  paper's Table 1, the capped fraction, and where the units sit on the clearance scale
  (:func:`constants_robot`), and the entropy as training goes on (:func:`constants_trace`);

and :func:`constants_summary` answers the map's four questions in sentences generated from
those tables.  A point is named as its variant (``default`` for the run's own constants) and
described by its settings: ``eps0``, ``eps_max`` (None: no cap) and ``lambda_final``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from mcng.experiment.magnification import THEORY_TOLERANCE

# The settings that place a point on the map, in the tables' order.
SETTINGS = ("eps0", "eps_max", "lambda_final")
# The share of a mcNG2 run's trace whose entropy change the summary reports: the last quarter.
LAST_SHARE = 0.25


def point_settings(gas: Mapping[str, Any]) -> dict[str, Any]:
    """A point's place on the map, from its ``gas`` section: eps0, eps_max (None: no cap) and
    lambda_final."""
    return {"eps0": float(gas["eps0"]),
            "eps_max": None if gas["eps_max"] is None else float(gas["eps_max"]),
            "lambda_final": float(gas["lambda_final"])}


def _point_columns(point: str, settings: Mapping[str, Any]) -> dict[str, Any]:
    cap = settings["eps_max"]
    return {"point": point, "eps0": settings["eps0"],
            "eps_max": np.nan if cap is None else cap,
            "cap": "none" if cap is None else f"{cap:g}",
            "lambda_final": settings["lambda_final"]}


def constants_theory(points: Mapping[str, Mapping[str, Any]],
                     cases: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Per point and controlled case (m ≠ 0) of the theory check under the literal rule at the
    point's λ_f: α' beside α(m+1), its error and whether it meets the theory within
    ±THEORY_TOLERANCE, the entropy, the capped fraction and the diverged replicates.

    ``cases`` maps each point to its ``magnification_cases`` table (literal rule, the point's
    λ_f); the plain cases (m = 0) are left out: no constant of the rule acts on them.
    """
    frames = []
    for point, settings in points.items():
        table = cases[point]
        table = table.loc[(table["control"] == "literal") & (table["m"] != 0.0)
                          & np.isclose(table["lambda_final"], settings["lambda_final"])]
        if table.empty:
            raise ValueError(f"point {point!r}: no literal case with m != 0 at λ_f = "
                             f"{settings['lambda_final']:g}")
        error = table["alpha_measured"] - table["alpha_theory"]
        frames.append(pd.DataFrame({
            **_point_columns(point, settings),
            "dim": table["dim"].to_numpy(), "m": table["m"].to_numpy(),
            "alpha_theory": table["alpha_theory"].to_numpy(),
            "alpha_measured": table["alpha_measured"].to_numpy(),
            "alpha_std": table["alpha_std"].to_numpy(),
            "alpha_error": error.to_numpy(),
            "meets_theory": (error.abs() <= THEORY_TOLERANCE).to_numpy(),
            "entropy": table["entropy"].to_numpy(),
            "entropy_max": table["entropy_max"].to_numpy(),
            "capped_fraction": table["capped_fraction"].to_numpy(),
            "replicates": table["replicates"].to_numpy(),
            "diverged": table["diverged"].to_numpy() if "diverged" in table else 0,
        }))
    return pd.concat(frames, ignore_index=True)


def constants_robot(points: Mapping[str, Mapping[str, Any]],
                    entropy: Mapping[str, pd.DataFrame],
                    representation: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Per point and literal net on the robot's data: the winner entropy over seeds (mean, sd,
    range) beside the paper's Table 1 value and the plain net's, whether the paper's value lies
    within the seeds' range, the capped fraction, and where the units sit (the share coding
    near views, the plain net's, the median clearance of the units).

    ``entropy`` and ``representation`` map each point to its ``entropy.csv`` and
    ``representation.csv``.
    """
    rows = []
    for point, settings in points.items():
        table = entropy[point]
        places = representation[point].set_index("net")
        for row in table.loc[table["control"] == "literal"].itertuples(index=False):
            net, plain = row.net_controlled, row.compared_with
            paper = row.paper_entropy_controlled
            rows.append({
                **_point_columns(point, settings), "net": net, "steps": int(row.steps),
                "n_seeds": int(row.n_seeds),
                "entropy": row.entropy_controlled_mean, "entropy_sd": row.entropy_controlled_sd,
                "entropy_min": row.entropy_controlled_min,
                "entropy_max_seed": row.entropy_controlled_max,
                "h_max": row.h_max, "paper_entropy": paper,
                "paper_in_range": bool(pd.notna(paper) and row.entropy_controlled_min <= paper
                                       <= row.entropy_controlled_max),
                "plain_net": plain, "plain_entropy": row.entropy_ng_mean,
                "capped_fraction": row.capped_fraction_mean,
                "unit_share_near": places.loc[net, "unit_share_near"],
                "plain_unit_share_near": places.loc[plain, "unit_share_near"],
                "data_share_near": places.loc[net, "data_share_near"],
                "median_unit_clearance": places.loc[net, "median_unit_clearance"],
            })
    return pd.DataFrame(rows)


def constants_trace(points: Mapping[str, Mapping[str, Any]],
                    gases: Mapping[str, Iterable[Mapping[str, Any]]]) -> pd.DataFrame:
    """Per point, literal net and checkpoint of the entropy trace the gases record: the mean
    and sd over seeds of the winner entropy at that training step.

    ``gases`` maps each point to records with ``net``, ``seed`` and ``entropy_trace`` (the
    trained gas's (step, entropy) rows).
    """
    frames = []
    for point, settings in points.items():
        records = [pd.DataFrame({"net": str(r["net"]), "seed": int(r["seed"]),
                                 "step": np.asarray(r["entropy_trace"])[:, 0].astype(int),
                                 "entropy": np.asarray(r["entropy_trace"])[:, 1]})
                   for r in gases[point]]
        if not records:
            continue
        trace = (pd.concat(records).groupby(["net", "step"], sort=True)["entropy"]
                 .agg(entropy="mean", entropy_sd="std", n_seeds="count").reset_index())
        frames.append(trace.assign(**_point_columns(point, settings)))
    columns = ["point", "eps0", "eps_max", "cap", "lambda_final", "net", "step", "entropy",
               "entropy_sd", "n_seeds"]
    if not frames:
        return pd.DataFrame(columns=columns)
    return pd.concat(frames, ignore_index=True)[columns]


# ---------------------------------------------------------------------- the sentences


def _where(row: Any) -> str:
    return f"eps0 = {row.eps0:g}, eps_max = {row.cap}, λ_f = {row.lambda_final:g}"


def _case(dim: int, m: float) -> str:
    return f"{dim}-D, m = {m:g}"


def theory_sentences(theory: pd.DataFrame) -> list[str]:
    """Per controlled case: the settings at which eq. 4.9 meets α(m+1), or the closest miss;
    and what the uncapped rule (eq. 4.9 as written) does."""
    sentences = []
    for (dim, m), rows in theory.groupby(["dim", "m"], sort=True):
        target = rows["alpha_theory"].iloc[0]
        met = rows.loc[rows["meets_theory"]]
        if not met.empty:
            where = "; ".join(f"{_where(r)} ({r.alpha_measured:.3f} ± {r.alpha_std:.3f})"
                              for r in met.itertuples(index=False))
            sentences.append(f"{_case(dim, m)} (theory α(m+1) = {target:.3f}): within "
                             f"±{THEORY_TOLERANCE:g} at {len(met)} of {len(rows)} settings: "
                             f"{where}.")
        else:
            fitted = rows.loc[rows["alpha_measured"].notna()]
            if fitted.empty:
                sentences.append(f"{_case(dim, m)} (theory {target:.3f}): no setting gives a "
                                 "map of the density.")
                continue
            best = fitted.loc[fitted["alpha_error"].abs().idxmin()]
            sentences.append(
                f"{_case(dim, m)} (theory α(m+1) = {target:.3f}): no setting of the "
                f"{len(rows)} meets it within ±{THEORY_TOLERANCE:g}; the closest is "
                f"{best.alpha_measured:.3f} ± {best.alpha_std:.3f} at {_where(best)} "
                f"({100 * best.capped_fraction:.1f} % of steps capped).")
    uncapped = theory.loc[theory["cap"] == "none"]
    if not uncapped.empty:
        lost, total = int(uncapped["diverged"].sum()), int(uncapped["replicates"].sum())
        sentences.append(
            f"As written (no cap), the rate exceeds 1 and carries prototypes out of the data: "
            f"{lost} of {total} replicates over {len(uncapped)} uncapped cases and settings "
            "diverged." if lost else
            f"As written (no cap), no replicate diverged ({total} over {len(uncapped)} cases "
            "and settings).")
    return sentences


def table1_sentences(robot: pd.DataFrame, default: str) -> list[str]:
    """Per literal net: is the paper's Table 1 value within the seeds' range at the default's
    constants, and at how many of the map's points; the entropy's span over the map."""
    sentences = []
    for net, rows in robot.groupby("net", sort=False):
        paper = rows["paper_entropy"].iloc[0]
        if pd.isna(paper):
            sentences.append(f"{net}: the paper's Table 1 has no value at {rows['steps'].iloc[0]} "
                             "steps; over the map the mean entropy runs from "
                             f"{rows['entropy'].min():.3f} to {rows['entropy'].max():.3f}.")
            continue
        ours = rows.loc[rows["point"] == default].iloc[0]
        matched = rows.loc[rows["paper_in_range"]]
        where = "; ".join(_where(r) for r in matched.itertuples(index=False)) or "none"
        sentences.append(
            f"{net} (paper {paper:.3f}): {ours.entropy:.3f} ± {ours.entropy_sd:.3f} at the "
            f"default's constants ({'within' if ours.paper_in_range else 'outside'} the seeds' "
            f"range); over the map the mean entropy runs from {rows['entropy'].min():.3f} to "
            f"{rows['entropy'].max():.3f}{_plain(ours)}, "
            f"and the paper's value is within the seeds' range at {len(matched)} of "
            f"{len(rows)} settings: {where}.")
    return sentences


def _plain(row: Any) -> str:
    """The plain net's entropy in parentheses, where a plain net of the same steps exists."""
    if pd.isna(row.plain_entropy):
        return ""
    return f" (plain {row.plain_net} {row.plain_entropy:.3f})"


def cap_sentences(theory: pd.DataFrame, robot: pd.DataFrame) -> list[str]:
    """Per cap value: the capped fraction on the known densities and on the robot's data, and
    the mean |α' − α(m+1)|; and the rank correlation of capped fraction and |error|."""
    sentences = []
    caps = list(dict.fromkeys(theory.sort_values("eps_max", na_position="last")["cap"]))
    for cap in caps:
        known = theory.loc[theory["cap"] == cap]
        fitted = known.loc[known["alpha_measured"].notna()]
        error = (f"mean |α' − α(m+1)| {fitted['alpha_error'].abs().mean():.3f}"
                 if not fitted.empty else "no map of the density")
        on_robot = robot.loc[robot["cap"] == cap, "capped_fraction"]
        sentences.append(
            f"eps_max = {cap}: {100 * known['capped_fraction'].mean():.1f} % of the known "
            f"densities' steps capped ({error}); "
            f"{100 * on_robot.mean():.1f} % of the literal nets' steps on the robot's data.")
    capped = theory.loc[(theory["cap"] != "none") & theory["alpha_measured"].notna()]
    if len(capped) > 2:
        rho = capped["capped_fraction"].corr(capped["alpha_error"].abs(), method="spearman")
        sentences.append(f"Over the capped settings the capped fraction and |α' − α(m+1)| have "
                         f"Spearman's ρ = {rho:.2f} ({len(capped)} cases and settings).")
    return sentences


def trace_sentences(trace: pd.DataFrame, robot: pd.DataFrame,
                    last_share: float = LAST_SHARE, default: str = "default") -> list[str]:
    """Per literal net: its change at the ``default`` point over the last ``last_share`` of the
    training steps, at how many settings the entropy changes there by more than the seeds' sd
    of the final entropy, and the largest such change."""
    sentences = []
    for net, rows in trace.groupby("net", sort=False):
        steps = int(rows["step"].max())
        cut = steps * (1.0 - last_share)
        changes = []
        for point, mine in rows.groupby("point", sort=False):
            final = mine.loc[mine["step"] == mine["step"].max()].iloc[0]
            before = mine.loc[mine["step"] <= cut]
            if before.empty:
                continue
            start = before.loc[before["step"].idxmax()]
            spread = robot.loc[(robot["point"] == point) & (robot["net"] == net), "entropy_sd"]
            sd = float(spread.iloc[0]) if len(spread) else np.nan
            changes.append((final.entropy - start.entropy, sd, mine.iloc[0], point))
        if not changes:
            continue
        moving = [c for c in changes if not np.isnan(c[1]) and abs(c[0]) > c[1]]
        largest = max(changes, key=lambda c: abs(c[0]))
        ours = next((c for c in changes if c[3] == default), None)
        at_default = ("" if ours is None else
                      f"at the default's constants by {ours[0]:+.4f} (seeds' sd {ours[1]:.4f}); ")
        sentences.append(
            f"{net} ({steps} steps): over the last {100 * last_share:.0f} % of its steps the "
            f"mean entropy changes {at_default}by more than the seeds' sd at {len(moving)} of "
            f"{len(changes)} settings (the largest change {largest[0]:+.4f} at "
            f"{_where(largest[2])}).")
    return sentences


def constants_summary(theory: pd.DataFrame, robot: pd.DataFrame, trace: pd.DataFrame,
                      default: str = "default") -> pd.DataFrame:
    """The map's four questions, each with its answer in sentences generated from the tables
    (``default``: the point at the run's own constants)."""
    answers: Sequence[tuple[str, list[str]]] = (
        ("Does eq. 4.9 meet α(m+1) at some setting?", theory_sentences(theory)),
        ("Is the Table 1 match robust over the map?", table1_sentences(robot, default)),
        ("What does the cap do?", cap_sentences(theory, robot)),
        ("Has the entropy settled by the end of training?", trace_sentences(trace, robot)),
    )
    return pd.DataFrame([{"question": question, "answer": " ".join(sentences)}
                         for question, sentences in answers])
