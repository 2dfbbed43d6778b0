"""Sensory situations by geometry: clearance, kind of situation, and where a gas puts its units.

The paper's premise (its section 6) is that statistical clusterers under-resolve "rarely
occurring, yet relevant situations" and that magnification control "emphasizes situations
with a low probability".  This module makes the premise measurable on a random walk:

* the **clearance** of a pose is the distance from the robot's edge to the nearest surface
  (wall or obstacle footprint): centre distance minus the body radius, negative on overlap;
* a frame is **near** when its clearance is below ``near`` (metres); a near frame is of kind
  ``wall`` when the nearest surface is a wall, else ``obstacle ahead`` when the nearest point
  lies within ``ahead_deg`` of the heading and ``obstacle at the side`` otherwise; every other
  frame is ``free space``;
* per gas, every prototype gets the frames it wins (nearest prototype in sensory space); its
  **clearance** is the median clearance of those frames, and it **codes near views** when
  most of its frames are near.  The share of such prototypes beside the share of near frames
  in the data, and the quantisation error on near and on free frames, show whether a net
  puts more units on the rare critical views than the data's own frequency would.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from mcng.experiment.power import family_level, power_columns
from mcng.experiment.seedstats import INTERVAL, seed_test, verdict
from mcng.learning.gas import winners
from mcng.learning.kinds import NET_KINDS
from mcng.world.scenario import Scenario

FREE, AHEAD, SIDE, WALL = "free space", "obstacle ahead", "obstacle at the side", "wall"
KINDS = (FREE, AHEAD, SIDE, WALL)
# How the claims table names the representation claims' statistic.
REPRESENTATION_TEST = ("per-seed difference in the share of units coding near views (paired: "
                       "same walk and initial prototypes): exact sign-flip test over seeds, "
                       f"one-sided; {INTERVAL} over seeds; margin {{margin:g}}")


def nearest_surface(scenario: Scenario, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray,
                                                                  np.ndarray]:
    """Per point (n, 2): distance from the centre to the nearest surface, that surface's
    nearest point (n, 2), and whether it is a wall (n,) bool.  Negative inside an obstacle."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    x, y = xy[:, 0], xy[:, 1]
    # The four walls: distance and nearest point (the foot of the perpendicular).
    dists = [x, scenario.width - x, y, scenario.height - y]
    points = [np.c_[np.zeros_like(x), y], np.c_[np.full_like(x, scenario.width), y],
              np.c_[x, np.zeros_like(y)], np.c_[x, np.full_like(y, scenario.height)]]
    walls = [True] * 4
    for ob in scenario.obstacles:
        if ob.shape == "cylinder":
            offset = xy - np.asarray(ob.center)
            norm = np.hypot(offset[:, 0], offset[:, 1])
            safe = np.where(norm > 0, norm, 1.0)[:, None]
            dists.append(norm - float(ob.radius))
            points.append(np.asarray(ob.center) + offset / safe * float(ob.radius))
        else:
            gap, point, inside = _polygon_distance(ob.polygon(), xy)
            dists.append(np.where(inside, -gap, gap))
            points.append(point)
        walls.append(False)
    dist = np.stack(dists)                      # (surfaces, n)
    best = np.argmin(dist, axis=0)
    columns = np.arange(xy.shape[0])
    nearest = np.stack(points)[best, columns]   # (n, 2)
    return dist[best, columns], nearest, np.asarray(walls)[best]


def _polygon_distance(corners: np.ndarray, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray,
                                                                    np.ndarray]:
    """Distance to the boundary of a counterclockwise polygon, nearest points, inside flags."""
    a = corners[None, :, :]
    e = (np.roll(corners, -1, axis=0) - corners)[None, :, :]
    p = xy[:, None, :]
    t = np.clip(((p - a) * e).sum(axis=2) / (e * e).sum(axis=2), 0.0, 1.0)
    foot = a + t[..., None] * e                  # (n, edges, 2)
    gaps = np.hypot(*(p - foot).transpose(2, 0, 1))
    k = np.argmin(gaps, axis=1)
    rows = np.arange(xy.shape[0])
    cross = e[..., 0] * (p[..., 1] - a[..., 1]) - e[..., 1] * (p[..., 0] - a[..., 0])
    return gaps[rows, k], foot[rows, k], np.all(cross > 0, axis=1)


def clearance(scenario: Scenario, poses: np.ndarray, radius: float) -> np.ndarray:
    """Distance (m) from the robot's edge to the nearest surface for poses (n, >= 2)."""
    dist, _, _ = nearest_surface(scenario, np.asarray(poses)[:, :2])
    return dist - float(radius)


def situation_kinds(scenario: Scenario, poses: np.ndarray, radius: float, near: float,
                    ahead_deg: float = 45.0) -> np.ndarray:
    """The kind of situation (one of :data:`KINDS`) of each pose (n, 3): x, y, heading."""
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    dist, nearest, wall = nearest_surface(scenario, poses[:, :2])
    bearing = np.arctan2(nearest[:, 1] - poses[:, 1], nearest[:, 0] - poses[:, 0])
    relative = np.abs(np.remainder(bearing - poses[:, 2] + np.pi, 2 * np.pi) - np.pi)
    is_near = dist - radius < near
    ahead = relative <= np.deg2rad(ahead_deg)
    kinds = np.full(poses.shape[0], FREE, dtype=object)
    kinds[is_near & wall] = WALL
    kinds[is_near & ~wall & ahead] = AHEAD
    kinds[is_near & ~wall & ~ahead] = SIDE
    return kinds


def situation_shares(kinds: np.ndarray) -> dict[str, float]:
    """Share of frames of each kind, in the order of :data:`KINDS`."""
    kinds = np.asarray(kinds)
    return {kind: float(np.mean(kinds == kind)) if kinds.size else np.nan for kind in KINDS}


def clearance_histogram(values: np.ndarray, edges: Sequence[float]) -> pd.DataFrame:
    """Share of frames per clearance bin ``[edges[i], edges[i + 1])``; values below the first
    edge count in the first bin, and a last open bin takes everything from the last edge."""
    edges = np.asarray(edges, dtype=np.float64)
    bins = np.r_[edges, np.inf]
    counts, _ = np.histogram(np.maximum(values, edges[0]), bins=bins)
    return pd.DataFrame({"clearance_low": bins[:-1], "clearance_high": bins[1:],
                         "share": counts / max(len(values), 1)})


def prototype_placement(prototypes: np.ndarray, data: np.ndarray, clearances: np.ndarray,
                        near: float) -> pd.DataFrame:
    """Per prototype: frames won, their median clearance, and whether most of them are near.

    A prototype that wins no frame has no clearance (NaN) and codes no near view.
    """
    prototypes = np.ascontiguousarray(prototypes, dtype=np.float64)
    data = np.ascontiguousarray(data, dtype=np.float64)
    return _placement(winners(data, prototypes), prototypes.shape[0], clearances, near)


def _placement(won: np.ndarray, n_units: int, clearances: np.ndarray,
               near: float) -> pd.DataFrame:
    rows = []
    for unit in range(n_units):
        mine = clearances[won == unit]
        rows.append({"unit": unit, "frames": int(mine.size),
                     "median_clearance": float(np.median(mine)) if mine.size else np.nan,
                     "near_share": float(np.mean(mine < near)) if mine.size else np.nan,
                     "codes_near": bool(mine.size and np.mean(mine < near) > 0.5)})
    return pd.DataFrame(rows)


def representation_summary(prototypes: np.ndarray, data: np.ndarray, clearances: np.ndarray,
                           near: float) -> dict[str, Any]:
    """One gas on one random walk: share of units coding near views against the data's share,
    and the quantisation error on near and on free frames."""
    prototypes = np.ascontiguousarray(prototypes, dtype=np.float64)
    data = np.ascontiguousarray(data, dtype=np.float64)
    won = winners(data, prototypes)
    placement = _placement(won, prototypes.shape[0], clearances, near)
    error = np.linalg.norm(data - prototypes[won], axis=1)
    is_near = clearances < near
    return {
        "n_units": int(prototypes.shape[0]),
        "units_near": int(placement["codes_near"].sum()),
        "unit_share_near": float(placement["codes_near"].mean()),
        "data_share_near": float(is_near.mean()),
        "median_unit_clearance": float(placement["median_clearance"].median()),
        "qe_near": float(error[is_near].mean()) if is_near.any() else np.nan,
        "qe_free": float(error[~is_near].mean()) if (~is_near).any() else np.nan,
    }


def paired_unit_shares(by_seed: pd.DataFrame, net: str, reference: str) -> pd.DataFrame:
    """Per seed (the index, sorted): ``net``'s and ``reference``'s ``unit_share_near``.

    The nets of a seed are paired (the same walk, the same initial prototypes), so a seed that
    one of them lacks is not dropped but refused: a ValueError names the net and the seeds.
    """
    shares = {name: by_seed.loc[by_seed["net"] == name].set_index("seed")["unit_share_near"]
              for name in (net, reference)}
    seeds = set(shares[net].index) | set(shares[reference].index)
    for name, share in shares.items():
        missing = sorted(int(s) for s in seeds - set(share.index))
        if missing:
            raise ValueError(f"representation: net {name!r} has no placement for seeds "
                             f"{missing}, which its pair ({net} vs {reference}) needs")
    return pd.DataFrame({"net": shares[net], "reference": shares[reference]}).sort_index()


def more_units_near_verdict(by_seed: pd.DataFrame, net: str, reference: str = "ng",
                            confidence: float = 0.95, margin: float = 0.05,
                            n_bootstrap: int = 2000, seed: int = 0) -> dict[str, Any]:
    """Does ``net`` put a larger share of its units on near views than ``reference``?

    The seed is the unit: a seed's units are trained together, one gas, so they are not
    independent replications.  Per seed the effect is the difference of the two nets' shares
    of units coding near views (:func:`paired_unit_shares`); its mean over seeds is judged by
    :func:`mcng.experiment.seedstats.seed_test` (one-sided, greater than 0, with ``margin``),
    as the behaviour claims are.  ``seed_test`` holds the :class:`SeedTest`, for judging again
    at an adjusted p-value.
    """
    shares = paired_unit_shares(by_seed, net, reference)
    differences = (shares["net"] - shares["reference"]).to_numpy(float)
    result = seed_test(differences, 0.0, "greater", margin, confidence, n_bootstrap, seed)
    higher, lower = int((differences > 0).sum()), int((differences < 0).sum())
    return {"net": net, "reference": reference, "seeds": result.n,
            "observed": (f"per seed share of units near: {shares['net'].mean():.2f} vs "
                         f"{shares['reference'].mean():.2f} (mean over {result.n} "
                         f"seed{'' if result.n == 1 else 's'}; "
                         f"higher in {higher}, lower in {lower})"),
            "test": REPRESENTATION_TEST.format(margin=margin),
            "effect": result.effect, "effect_low": result.low, "effect_high": result.high,
            "p_value": result.p_value, "verdict": result.verdict, "seed_test": result}


def judged_at(row: Mapping[str, Any], p_adjusted: float, confidence: float = 0.95,
              margin: float = 0.05) -> str:
    """A verdict row of :func:`representation_verdicts` judged again at ``p_adjusted`` (Holm
    over a family that holds other sources' claims too), from its interval: the rule of
    :func:`mcng.experiment.seedstats.verdict` for "more than the reference" with the claims'
    margin."""
    return verdict(p_adjusted, float(row["effect_low"]), float(row["effect_high"]), 0.0,
                   "greater", margin, confidence)


def sensory_table(scenario: Scenario, walks: Mapping[int, Mapping[str, np.ndarray]],
                  radius: float, settings: Mapping[str, Any]) -> pd.DataFrame:
    """Per seed's random walk: the share of frames near anything (clearance < ``near``), far
    from everything (> ``far``), of collisions, and of each kind of situation."""
    rows = []
    for seed, walk in walks.items():
        values = clearance(scenario, walk["poses"], radius)
        kinds = situation_kinds(scenario, walk["poses"], radius, settings["near"],
                                settings["ahead_deg"])
        rows.append({"seed": int(seed), "scenario": scenario.name, "frames": int(values.size),
                     "near_share": float(np.mean(values < settings["near"])),
                     "far_share": float(np.mean(values > settings["far"])),
                     "collision_share": float(np.mean(walk["collisions"])),
                     **{f"share_{kind.replace(' ', '_')}": share
                        for kind, share in situation_shares(kinds).items()}})
    return pd.DataFrame(rows)


def placement_table(records: Sequence[Mapping[str, Any]], near: float) -> pd.DataFrame:
    """Per net and seed: :func:`representation_summary` of the gas on that seed's walk.

    Each record holds ``seed``, ``net``, ``prototypes``, ``observations`` and ``clearance``.
    """
    rows = [{"net": r["net"], "seed": int(r["seed"]),
             **representation_summary(r["prototypes"], r["observations"], r["clearance"], near)}
            for r in records]
    return pd.DataFrame(rows)


def representation_table(by_seed: pd.DataFrame, references: Mapping[str, str | None],
                         confidence: float = 0.95, margin: float = 0.05,
                         kinds: Mapping[str, str] | None = None,
                         n_bootstrap: int = 2000) -> pd.DataFrame:
    """Per net over seeds: units coding near views against the data's share, the quantisation
    errors, and for a net that is not plain (``references[net]`` its plain net of the same
    size, None for a plain net) the verdict on "more units on the rare, critical views than NG"
    (:func:`more_units_near_verdict`, the seed the unit).

    The claims of one family (the ``family`` of the net's kind, ``kinds[net]`` a key of
    :data:`mcng.learning.kinds.NET_KINDS`, the controlled nets' "representation" when not
    given) are decided on the p-value Holm-adjusted over that family (``p_adjusted``): a utility
    net's claim, beyond the paper, leaves the paper's adjusted p-values as they are.  A claim
    left undecided gets the power columns at Bonferroni's level over its family
    (:func:`mcng.experiment.power.power_columns`).
    """
    from mcng.experiment.multiplicity import holm_adjusted

    rows, tests = [], {}
    for net, reference in references.items():
        mine = by_seed[by_seed["net"] == net]
        row = {"net": net, "seeds": int(mine["seed"].nunique()),
               "units_near": int(mine["units_near"].sum()),
               "units": int(mine["n_units"].sum()),
               "unit_share_near": float(mine["units_near"].sum() / mine["n_units"].sum()),
               "data_share_near": float(mine["data_share_near"].mean()),
               "median_unit_clearance": float(mine["median_unit_clearance"].median()),
               "qe_near": float(mine["qe_near"].mean()), "qe_free": float(mine["qe_free"].mean())}
        # A plain net is the reference; a kind with no claim on where its units sit (a net
        # that learns while acting: its claim is about time) is shown, not judged.
        if reference is None or not _kind(kinds, net).family:
            claim = {"reference": "", "observed": "", "test": "", "effect": np.nan,
                     "effect_low": np.nan, "effect_high": np.nan, "p_value": np.nan,
                     "verdict": ""}
        else:
            found = more_units_near_verdict(by_seed, net, reference, confidence, margin,
                                            n_bootstrap)
            tests[net] = found["seed_test"]
            claim = {key: found[key] for key in ("reference", "observed", "test", "effect",
                                                 "effect_low", "effect_high", "p_value",
                                                 "verdict")}
        rows.append({**row, **claim})
    frame = pd.DataFrame(rows)
    frame["p_adjusted"] = np.nan
    frame["detectable_effect"] = np.nan
    frame["seeds_needed"] = np.nan
    families = frame["net"].map(lambda net: _kind(kinds, net).family)
    for family in families[frame["net"].isin(tests)].unique():
        judged = frame["net"].isin(tests) & (families == family)
        adjusted = holm_adjusted(frame.loc[judged, "p_value"].to_numpy(float))
        level = family_level(confidence, int(np.sum(~np.isnan(adjusted))))
        for index, p_adjusted in zip(frame.index[judged], adjusted, strict=True):
            result = tests[frame.at[index, "net"]]
            decided = result.judged_at(float(p_adjusted))
            frame.loc[index, ["p_adjusted", "verdict"]] = [float(p_adjusted), decided]
            frame.loc[index, ["detectable_effect", "seeds_needed"]] = list(
                power_columns(result, level, decided).values())
    return frame


def _kind(kinds: Mapping[str, str] | None, net: str) -> Any:
    """The :class:`~mcng.learning.nets.NetKind` of ``net`` (a controlled net's if not given)."""
    return NET_KINDS[(kinds or {}).get(net, "literal")]


def representation_claim_id(net: str, reference: str) -> str:
    """The id of the claim "``net`` puts more units on near views than ``reference``"."""
    return f"representation_{net}_more_near_units_than_{reference}"


def representation_verdicts(table: pd.DataFrame,
                             kinds: Mapping[str, str] | None = None) -> list[dict[str, Any]]:
    """The verdict rows of :func:`representation_table` (nets that are not plain only) in the
    columns of :data:`mcng.experiment.verdicts.VERDICT_COLUMNS`, for the ``claims`` stage; the
    unit is the seed (:func:`more_units_near_verdict`).  Each claim names its net and the
    premise it tests as its kind does (``kinds``: as in :func:`representation_table`)."""
    rows = []
    for row in table.to_dict("records"):
        if not isinstance(row.get("reference"), str) or not row["reference"]:
            continue
        kind = _kind(kinds, row["net"])
        rows.append({
            "id": representation_claim_id(row["net"], row["reference"]),
            "section": "6",
            "claim": (f"The {kind.noun} {row['net']} puts more units on rare, critical (near) "
                      f"views than {row['reference']}."),
            "paper": kind.premise,
            "test": row["test"], "unit": "seed", "unit_count": int(row["seeds"]),
            "group": row["net"], "reference": row["reference"],
            "observed": (f"{row['observed']}; near views are {row['data_share_near']:.3f} of "
                         "the frames"),
            "effect": row["effect"], "effect_low": row["effect_low"],
            "effect_high": row["effect_high"], "p_value": row["p_value"],
            "family": kind.family, "p_adjusted": row["p_adjusted"],
            "verdict": row["verdict"], "detectable_effect": row["detectable_effect"],
            "seeds_needed": row["seeds_needed"],
        })
    return rows
