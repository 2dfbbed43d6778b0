"""Behaviour statistics over trials, and verdicts on the paper's behavioural claims.

The paper shows one trial per net and start (its Figure 3).  Here every net has trials over
seeds and jittered starts.  **The seed is the unit of replication**: a seed trains one gas and
one set of weights that all its trials reuse, and the nets of a seed are tried from the same
start poses with the same noise seeds.  So (see :mod:`mcng.experiment.seedstats`):

* :func:`behaviour_table` gives, per net and side, the mean of the per-seed rates with a
  bootstrap interval over seeds (``by=(..., "seed")`` gives the per-seed rows, with Wilson
  intervals over the seed's trials);
* every claim of ``data/paper/behaviour_claims.yaml`` is reduced to one number per seed and
  tested over seeds with the exact sign-flip test:

  - ``rate`` (a net collides / does not collide from a start): the seed's rate against
    ``threshold``, for every net and side named (all must agree; the largest p-value is
    reported, an intersection-union test needs no multiplicity correction);
  - ``compare`` on a yes/no quantity (collided, reached_goal): the seed's rate difference,
    group minus reference (paired: the same starts and noise seeds);
  - ``compare`` on a numeric quantity: the seed's Cliff's delta P(X > Y) - P(X < Y) of the
    group's trials X against the reference's Y.  A claim on the onset of the avoidance
    (quantity ``onset``) is judged on the onset metric its ``onset_metric`` names.  A trial
    that never avoided has no onset: it counts as avoiding later than any trial that did
    (+inf); other missing values are dropped.

The claims judged together (the whole file, in the workflow) are one family: their p-values
are Holm-adjusted (:mod:`mcng.experiment.multiplicity`) and the verdicts decided on the
adjusted ones; a claim left "not decidable" gets the effect its seeds could detect and the
seeds its observed effect would need (:mod:`mcng.experiment.power`).

Claims are checked when loaded (:func:`mcng.experiment.claims.load_claims`): an unknown kind,
quantity,
direction, side or key is refused with the claim's id named, before anything is computed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from mcng.experiment import approach
from mcng.experiment.claims import (
    BINARY_QUANTITIES,
    DEFAULT_MARGIN,
    DEFAULT_THRESHOLD,
    ONSET,
    ONSET_METRICS,
    SIDE_ORDER,
    check_claim,
    load_claims,
    load_figure3,
)
from mcng.experiment.multiplicity import holm_adjusted
from mcng.experiment.net_names import NET_ORDER
from mcng.experiment.power import family_level, power_columns
from mcng.experiment.seedstats import (
    INTERVAL,
    SeedTest,
    bootstrap_mean_interval,
    seed_test,
    wilson_interval,
)
from mcng.experiment.trial_path import TrialPath, split_trials
from mcng.experiment.trials import trial_metrics
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE
from mcng.world.robot import RobotConfig

__all__ = ["check_claim", "load_claims", "load_figure3", "wilson_interval"]

# A trial without an onset avoided "never": later than every trial that had one.
_MISSING_AS = dict.fromkeys(ONSET_METRICS, np.inf)
# The heading-based onset: the heading this many turns further from the face of the obstacle
# ahead than at the start (the config's behaviour.onset_turns; docs/method.md says why three).
ONSET_TURNS = 3
TRIAL_KEYS = ("net", "side", "seed", "start")


def cliffs_delta(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) - P(X < Y) over all pairs; infinite values compare as usual, inf ties inf."""
    ys = np.sort(np.asarray(y, dtype=float))
    x = np.asarray(x, dtype=float)
    below = np.searchsorted(ys, x, side="left")  # y < x
    not_above = np.searchsorted(ys, x, side="right")  # y <= x
    return float((below.sum() - (ys.size - not_above).sum()) / (x.size * ys.size))


# ---------------------------------------------------------------------- tables


def trial_metrics_frame(
    trials: pd.DataFrame,
    scenario: Any = None,
    robot: Mapping[str, float] | None = None,
    free_space: Mapping[tuple[int, str], np.ndarray] | None = None,
    near: float = 0.1,
    onset_turns: int = ONSET_TURNS,
) -> pd.DataFrame:
    """Metrics of every trial in a long frame of trials (one row per step).

    ``trials`` has the trial columns of :func:`mcng.experiment.trials.run_trial` plus the keys
    ``net``, ``side``, ``seed`` and ``start`` that identify a trial; returns one row per trial.
    With a ``scenario`` and the ``robot``'s ``step_length``, ``radius`` (and ``turn_deg``, the
    robot's default if absent) the geometry of :mod:`mcng.experiment.approach` is added:
    ``approached`` (what a straight run from the start would hit), ``hit`` (what the collision
    hit), ``first_avoidance_step`` becomes the first turn away from the approached obstacle and
    ``heading_onset_step`` the step by which its heading has turned ``onset_turns`` turns away
    from the obstacle's face
    (:func:`mcng.experiment.approach.heading_onset_step`; ``first_turn_step`` stays the first
    turn of any kind).  With ``free_space[(seed, net)]`` (per assembly: does it code free space)
    ``near_free_space_share`` is the share of the first approach's steps within ``near`` metres
    of the hit point whose winning assembly codes free space.
    """
    keys = [k for k in TRIAL_KEYS if k in trials.columns]
    runs: dict[tuple[float, float, float], approach.StraightRun] = {}
    rows = []
    for key, path in split_trials(trials, keys):
        row = {**dict(zip(keys, key, strict=True)), **trial_metrics(path)}
        if scenario is not None:
            row.update(_approach_metrics(path, row, scenario, robot or {}, runs, free_space,
                                         near, onset_turns))
        rows.append(row)
    return pd.DataFrame(rows)


def _approach_metrics(path: TrialPath, row: Mapping[str, Any], scenario: Any,
                      robot: Mapping[str, float], runs: dict, free_space: Any,
                      near: float, onset_turns: int) -> dict[str, Any]:
    step_length, radius = float(robot["step_length"]), float(robot["radius"])
    pose = (float(path.x[0]), float(path.y[0]), float(path.heading[0]))
    if pose not in runs:  # the nets of a seed share their starts
        runs[pose] = approach.straight_run(scenario, pose, step_length, radius, 500)
    run = runs[pose]
    out = {"approached": run.hit, "straight_steps": run.steps,
           "hit": approach.collision_hit(scenario, path, step_length),
           "first_avoidance_step": approach.first_avoidance_step(path, run),
           "heading_onset_step": approach.heading_onset_step(
               path, run, onset_turns,
               math.radians(float(robot.get("turn_deg", RobotConfig.turn_deg))))}
    if free_space is not None and (row.get("seed"), row.get("net")) in free_space:
        codes_free = np.asarray(free_space[(row["seed"], row["net"])], dtype=bool)
        mask = approach.near_steps(path, run, near)
        assemblies = path.assembly[mask]
        out["near_steps"] = int(mask.sum())
        out["near_free_space_share"] = (float(codes_free[assemblies].mean()) if mask.any()
                                        else np.nan)
    return out


def behaviour_table(metrics: pd.DataFrame,
                    by: Sequence[str] = ("net", "side"),
                    confidence: float = 0.95,
                    n_bootstrap: int = 2000,
                    seed: int = 0) -> pd.DataFrame:
    """One row per net and side (or per ``by``): rates with intervals, and summaries.

    With ``"seed"`` in ``by`` each row is one seed and its intervals are Wilson intervals over
    the seed's trials.  Otherwise a rate is the mean of the per-seed rates and its interval a
    bootstrap over seeds (the unit of replication); ``n_seeds`` counts them.
    ``median_first_avoidance_step`` is over the trials that avoided at all;
    ``n_never_avoided`` counts those that did not; likewise ``median_first_turn_step`` and,
    where the metrics have it, ``median_heading_onset_step`` with ``n_no_heading_onset``.
    """
    per_seed = "seed" in by
    rows = []
    for key, group in metrics.groupby(list(by), sort=False):
        row = dict(zip(by, key if isinstance(key, tuple) else (key,), strict=True))
        row["n_trials"] = len(group)
        if not per_seed:
            row["n_seeds"] = int(group["seed"].nunique())
        for column, prefix in BINARY_QUANTITIES.items():
            k = int(group[column].astype(bool).sum())
            if per_seed:
                rate, (low, high) = k / len(group), wilson_interval(k, len(group), confidence)
            else:
                rates = group.groupby("seed")[column].mean().to_numpy(float)
                rate = float(rates.mean())
                low, high = bootstrap_mean_interval(rates, confidence, n_bootstrap,
                                                    np.random.default_rng(seed))
            row.update({f"{prefix}s": k, f"{prefix}_rate": rate,
                        f"{prefix}_low": low, f"{prefix}_high": high})
        first = group["first_avoidance_step"].astype(float)
        row["median_first_avoidance_step"] = float(first.median()) if first.notna().any() \
            else np.nan
        row["n_never_avoided"] = int(first.isna().sum())
        for column, count in (("first_turn_step", None),
                              ("heading_onset_step", "n_no_heading_onset")):
            if column in group:
                values = group[column].astype(float)
                row[f"median_{column}"] = float(values.median()) if values.notna().any() \
                    else np.nan
                if count is not None:
                    row[count] = int(values.isna().sum())
        for column in ("n_turns", "curvature", "cumulative_evaluation", "near_free_space_share"):
            if column in group:
                row[f"mean_{column}"] = float(group[column].astype(float).mean())
        rows.append(row)
    return _ordered(pd.DataFrame(rows), by)


def _ordered(frame: pd.DataFrame, by: Sequence[str]) -> pd.DataFrame:
    # The paper's order (NG, mcNG1, mcNG2; left, right), unknown names after, alphabetically.
    if frame.empty:
        return frame
    orders = {"net": NET_ORDER, "side": SIDE_ORDER}
    keys = {}
    for column in by:
        known = orders.get(column, ())
        keys[column] = frame[column].map(
            lambda v, known=known: (known.index(v), "") if v in known else (len(known), str(v)))
    order = pd.DataFrame(keys).apply(tuple, axis=1).sort_values().index
    return frame.loc[order].reset_index(drop=True)


# Receptive fields within this angle of straight ahead are the "front" fields.
FRONT_DEG = 45.0


def free_space_assemblies(prototypes: np.ndarray, field_azimuths_deg: Sequence[float],
                          level: float) -> np.ndarray:
    """Per assembly (prototype), whether it codes free space ahead: the mean of its front
    receptive fields (|azimuth| < FRONT_DEG) is below ``level`` (1 = yellow fills a field)."""
    azimuths = np.asarray(field_azimuths_deg, dtype=float)
    front = np.abs((azimuths + 180.0) % 360.0 - 180.0) < FRONT_DEG
    if not front.any():
        raise ValueError(f"no receptive field within {FRONT_DEG} degrees of straight ahead")
    return np.asarray(prototypes, dtype=float)[:, front].mean(axis=1) < level


# ---------------------------------------------------------------------- claims

def claim_verdicts(
    metrics: pd.DataFrame,
    claims: Iterable[Mapping[str, Any]],
    confidence: float = 0.95,
    n_bootstrap: int = 2000,
    seed: int = 0,
    family: str | None = "behaviour",
) -> pd.DataFrame:
    """One row per claim in the columns of :data:`mcng.experiment.verdicts.VERDICT_COLUMNS`: the
    test, the unit (seed) and how many, the observed values, the effect with its interval, the
    one-sided p-value, its Holm adjustment over the claims given (the ``family``; None judges
    each claim alone), the verdict on the adjusted p-value and, for a "not decidable", the
    power columns of :func:`mcng.experiment.power.power_columns`.  Every bootstrap draws from
    ``default_rng(seed)``."""
    judged = []
    sides = [*SIDE_ORDER, *sorted(set(metrics["side"]) - set(SIDE_ORDER))]
    for claim in claims:
        check_claim(claim, sides)
        judge = _rate_claim if claim["kind"] == "rate" else _compare_claim
        result, decide, weakest = judge(metrics, claim, confidence, n_bootstrap, seed)
        judged.append(({"id": claim["id"], "section": claim.get("section", ""),
                        "status": claim.get("status", "stated"),
                        "claim": " ".join(str(claim.get("text", "")).split()),
                        "paper": _paper_text(claim.get("paper")), "unit": "seed", **result},
                       decide, weakest))
    raw = [row["p_value"] for row, _, _ in judged]
    adjusted = holm_adjusted(raw) if family else np.asarray(raw, dtype=float)
    # Holm rejects at least what Bonferroni does: the power is stated at Bonferroni's level.
    level = family_level(confidence, int(np.sum(~np.isnan(adjusted))) if family else 1)
    rows = []
    for (row, decide, weakest), p_adjusted in zip(judged, adjusted, strict=True):
        row = {**row, "family": family or "", "p_adjusted": float(p_adjusted),
               "verdict": decide(float(p_adjusted))}
        rows.append({**row, **power_columns(weakest, level, row["verdict"])})
    return pd.DataFrame(rows)


def _paper_text(paper: Any) -> str:
    if isinstance(paper, Mapping):
        return "; ".join(f"{k}: {v}" for k, v in paper.items())
    return "" if paper is None else str(paper)


def _select(metrics: pd.DataFrame, nets: Sequence[str], sides: Sequence[str]) -> pd.DataFrame:
    return metrics[metrics["net"].isin(list(nets)) & metrics["side"].isin(list(sides))]


def _column(claim: Mapping[str, Any]) -> str:
    """The trial-metrics column a claim is judged on: an onset claim's stated onset metric."""
    return claim["onset_metric"] if claim["quantity"] == ONSET else claim["quantity"]


def _values(frame: pd.DataFrame, column: str) -> np.ndarray:
    values = frame[column].astype(float).to_numpy()
    if column in _MISSING_AS:
        return np.where(np.isnan(values), _MISSING_AS[column], values)
    return values[~np.isnan(values)]


def _rate_claim(metrics: pd.DataFrame, claim: Mapping[str, Any], confidence: float,
                n_bootstrap: int, seed: int) -> tuple[dict, Callable[[float], str], SeedTest]:
    quantity, direction = claim["quantity"], claim["direction"]
    threshold = float(claim.get("threshold", DEFAULT_THRESHOLD))
    parts, results = [], []
    for net in claim["nets"]:
        for side in claim["sides"]:
            trials = _select(metrics, [net], [side])
            rates = trials.groupby("seed")[quantity].mean().to_numpy(float) if len(trials) \
                else np.array([])
            result = seed_test(rates, threshold, direction, 0.0, confidence, n_bootstrap, seed)
            results.append(result)
            if result.n == 0:
                parts.append(f"{net} {side}: no trials")
                continue
            above = int((rates > threshold).sum())
            parts.append(f"{net} {side}: mean rate {result.effect:.2f} "
                         f"{_interval_text(result.low, result.high, result.n)}, above "
                         f"{threshold:g} in {above} of {result.n} seeds")
    verdicts = [r.verdict for r in results]
    verdict = (NOT_SUPPORTED if NOT_SUPPORTED in verdicts
               else SUPPORTED if all(v == SUPPORTED for v in verdicts) else UNDECIDABLE)

    def decide(p_adjusted: float) -> str:
        # Every part was supported at its own p-value; at the claim's adjusted one the claim
        # may not be, and then each part is judged again at that p-value.
        if verdict != SUPPORTED or p_adjusted < (1.0 - confidence) / 2.0:
            return verdict
        again = [r.judged_at(p_adjusted) for r in results]
        return NOT_SUPPORTED if NOT_SUPPORTED in again else UNDECIDABLE

    # The combination closest to failing carries the claim's effect.
    weakest = max(results, key=lambda r: -np.inf if np.isnan(r.p_value) else r.p_value) \
        if any(not np.isnan(r.p_value) for r in results) else results[0]
    return {
        "test": f"per-seed rate vs {threshold:g}: exact sign-flip test over seeds, one-sided "
                f"(max over {len(results)}); {INTERVAL} over seeds",
        "unit_count": min(r.n for r in results),
        "group": ", ".join(f"{n} {s}" for n in claim["nets"] for s in claim["sides"]),
        "reference": f"rate {'>' if direction == 'greater' else '<'} {threshold:g}",
        "observed": "; ".join(parts),
        "effect": weakest.effect, "effect_low": weakest.low, "effect_high": weakest.high,
        "p_value": float(np.nanmax([r.p_value for r in results]))
        if any(not np.isnan(r.p_value) for r in results) else np.nan,
        "verdict": verdict,
    }, decide, weakest


def _interval_text(low: float, high: float, n_seeds: int) -> str:
    # The bootstrap over seeds needs two of them; "[nan, nan]" would tell the reader nothing.
    if n_seeds < 2:
        return "(no interval from one seed)"
    return f"[{low:.2f}, {high:.2f}]"


def _compare_claim(metrics: pd.DataFrame, claim: Mapping[str, Any], confidence: float,
                   n_bootstrap: int, seed: int
                   ) -> tuple[dict, Callable[[float], str], SeedTest]:
    quantity, direction, sides = _column(claim), claim["direction"], claim["sides"]
    group = _select(metrics, claim["nets"], sides)
    reference = _select(metrics, claim["reference"], sides)
    binary = quantity in BINARY_QUANTITIES
    effects, texts = [], []
    for s in sorted(set(group["seed"]) & set(reference["seed"])):
        x = group[group["seed"] == s]
        y = reference[reference["seed"] == s]
        if binary:
            gx, gy = x[quantity].astype(float).mean(), y[quantity].astype(float).mean()
            effects.append(gx - gy)
            texts.append(f"{gx:.2f}/{gy:.2f}")
        else:
            vx, vy = _values(x, quantity), _values(y, quantity)
            if vx.size and vy.size:
                effects.append(cliffs_delta(vx, vy))
    margin = float(claim.get("margin", DEFAULT_MARGIN))
    result = seed_test(np.array(effects), 0.0, direction, margin, confidence, n_bootstrap, seed)
    side_text = "+".join(sides)
    if binary:
        test = "per-seed rate difference (paired: same starts)"
        observed = (f"rate {group[quantity].astype(float).mean():.2f} vs "
                    f"{reference[quantity].astype(float).mean():.2f}; per seed "
                    + (", ".join(texts) if texts else "none"))
    else:
        stated = " (the claim's onset_metric)" if claim["quantity"] == ONSET else ""
        test = f"per-seed Cliff's delta of the trials' {quantity}{stated}"
        observed = (f"median {_median_text(_values(group, quantity))} vs "
                    f"{_median_text(_values(reference, quantity))}; "
                    f"delta > 0 in {sum(e > 0 for e in effects)}, < 0 in "
                    f"{sum(e < 0 for e in effects)} of {len(effects)} seeds")
    return {
        "test": f"{test}: exact sign-flip test over seeds, one-sided; {INTERVAL} over seeds; "
                f"margin {margin:g}",
        "unit_count": result.n,
        "group": f"{'+'.join(claim['nets'])} ({side_text})",
        "reference": f"{'+'.join(claim['reference'])} ({side_text})",
        "observed": observed,
        "effect": result.effect, "effect_low": result.low, "effect_high": result.high,
        "p_value": result.p_value, "verdict": result.verdict,
    }, result.judged_at, result


def _median_text(values: np.ndarray) -> str:
    if values.size == 0:
        return "n/a"
    median = float(np.median(values))
    return "never" if np.isinf(median) else f"{median:.3g}"


# ---------------------------------------------------------------------- Figure 3, counted


def figure3_counts(metrics: pd.DataFrame, figure3: Mapping[str, Mapping[str, str]]
                   ) -> pd.DataFrame:
    """For the nominal starts (``start`` 0): in how many seeds each net does what the paper's
    Figure 3 shows (``figure3[net][side]`` is 'collision' or 'pass')."""
    nominal = metrics[metrics["start"] == 0]
    rows = []
    for net, sides in figure3.items():
        for side, outcome in sides.items():
            trials = nominal[(nominal["net"] == net) & (nominal["side"] == side)]
            if trials.empty:
                continue
            collided = trials["collided"].astype(bool)
            as_paper = int(collided.sum() if outcome == "collision" else (~collided).sum())
            verb = "collides" if outcome == "collision" else "passes"
            rows.append({"net": net, "side": side, "paper": outcome,
                         "seeds_as_paper": as_paper, "n_seeds": len(trials),
                         "summary": f"{net} {verb} from the {side}: {as_paper} of "
                                    f"{len(trials)} seeds"})
    return _ordered(pd.DataFrame(rows), ("net", "side"))
