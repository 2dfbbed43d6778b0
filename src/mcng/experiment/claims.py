"""The paper's claims as data: loading and checking ``data/paper/behaviour_claims.yaml``.

Light on purpose (PyYAML only): the workflow checks the file when it loads, before any job is
planned, so a claim that cannot be tested stops the run with its id named.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from mcng.common.yaml_files import load_yaml
from mcng.experiment.seedstats import DIRECTIONS
from mcng.experiment.verdicts import STATUSES

# The trials' sides: the nominal runs with their jittered starts, and the safe starts.
SIDE_ORDER = ("left", "right", "safe")
BINARY_QUANTITIES = {"collided": "collision", "reached_goal": "goal"}
# A claim on when the avoidance starts has quantity ONSET and names, in its `onset_metric`,
# which of the trial metrics' onsets it is judged on: stated with the claim, before any result.
ONSET = "onset"
ONSET_METRICS = ("first_turn_step", "first_avoidance_step", "heading_onset_step")
NUMERIC_QUANTITIES = (ONSET, "n_turns", "turn_fraction", "curvature", "cumulative_evaluation",
                      "near_free_space_share")
FIGURE3_OUTCOMES = ("collision", "pass")
# Figure 3 shows the nominal runs from the two starts.
FIGURE3_SIDES = ("left", "right")


KINDS = ("rate", "compare")
# What a claim without the key is judged with: the rate that separates "collides" from "does
# not", and the smallest effect that matters.
DEFAULT_THRESHOLD = 0.5
DEFAULT_MARGIN = 0.1
_COMMON_KEYS = {"id", "section", "status", "text", "kind", "quantity", "nets", "sides",
                "direction", "paper"}
_KIND_KEYS = {"rate": {"threshold"}, "compare": {"reference", "margin", "onset_metric"}}
_REQUIRED = {"rate": {"id", "kind", "quantity", "nets", "sides", "direction"},
             "compare": {"id", "kind", "quantity", "nets", "sides", "direction", "reference"}}


def load_claims(path: str | Path, sides: Sequence[str] = SIDE_ORDER,
                nets: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """The ``claims`` list of a behaviour-claims YAML file, each checked by
    :func:`check_claim` (trials exist for ``sides``; with ``nets``, every net it names is one
    of them)."""
    with open(path, encoding="utf-8") as handle:
        claims = list(load_yaml(handle)["claims"])
    for claim in claims:
        check_claim(claim, sides, nets)
    ids = [c["id"] for c in claims]
    repeated = [i for n, i in enumerate(ids) if i in ids[:n]]
    if repeated:
        raise ValueError(f"{path}: claim id {repeated[0]!r} is used more than once")
    return claims


def load_figure3(path: str | Path, nets: Sequence[str] | None = None
                 ) -> dict[str, dict[str, str]]:
    """The ``figure3`` mapping of the claims file: net -> side -> 'collision' or 'pass'.

    A net not among ``nets`` (when given) or a side that is not a nominal start is refused:
    the Figure 3 table would silently lose its row.
    """
    with open(path, encoding="utf-8") as handle:
        figure3 = load_yaml(handle).get("figure3", {})
    for net, sides in figure3.items():
        if nets is not None and net not in nets:
            raise ValueError(f"figure3.{net}: unknown net {net!r} (configured: "
                             f"{', '.join(nets)})")
        for side, outcome in sides.items():
            if side not in FIGURE3_SIDES:
                raise ValueError(f"figure3.{net}.{side}: unknown side {side!r} (expected one "
                                 f"of {FIGURE3_SIDES})")
            if outcome not in FIGURE3_OUTCOMES:
                raise ValueError(f"figure3.{net}.{side}: outcome must be 'collision' or "
                                 f"'pass', got {outcome!r}")
    return figure3


def check_claim(claim: Mapping[str, Any], sides: Sequence[str] = SIDE_ORDER,
                nets: Sequence[str] | None = None) -> None:
    """Refuse a claim that cannot be tested, naming its id and the offending key and value.

    With ``nets`` (the configured nets), a net of ``nets`` or ``reference`` outside them is
    refused: a pooled claim would silently drop it, a rate claim find no trials.
    """
    where = f"claim {claim.get('id')!r}"
    kind = claim.get("kind")
    if kind not in KINDS:
        raise ValueError(f"{where}: kind must be one of {KINDS}, got {kind!r}")
    missing = sorted(_REQUIRED[kind] - set(claim))
    if missing:
        raise ValueError(f"{where}: missing key {missing[0]!r}")
    unknown = sorted(set(claim) - _COMMON_KEYS - _KIND_KEYS[kind])
    if unknown:
        raise ValueError(f"{where}: unknown key {unknown[0]!r} for kind {kind!r}")
    if claim["direction"] not in DIRECTIONS:
        raise ValueError(f"{where}: direction must be one of {DIRECTIONS}, "
                         f"got {claim['direction']!r}")
    quantities = tuple(BINARY_QUANTITIES) + (NUMERIC_QUANTITIES if kind == "compare" else ())
    if claim["quantity"] not in quantities:
        raise ValueError(f"{where}: quantity must be one of {quantities}, "
                         f"got {claim['quantity']!r}")
    _check_onset_metric(claim, where)
    if claim.get("status", "stated") not in STATUSES:
        raise ValueError(f"{where}: status must be one of {STATUSES}, got {claim['status']!r}")
    for key in ("nets", "sides") + (("reference",) if kind == "compare" else ()):
        value = claim[key]
        if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
            raise ValueError(f"{where}: {key} must be a non-empty list of names, got {value!r}")
    if nets is not None:
        for key in ("nets", "reference"):
            for i, net in enumerate(claim.get(key, [])):
                if net not in nets:
                    raise ValueError(f"{where}: {key}[{i}]: unknown net {net!r} (configured: "
                                     f"{', '.join(nets)})")
    bad_sides = [s for s in claim["sides"] if s not in sides]
    if bad_sides:
        raise ValueError(f"{where}: unknown side {bad_sides[0]!r} (expected one of "
                         f"{tuple(sides)})")
    threshold = claim.get("threshold", DEFAULT_THRESHOLD)
    if kind == "rate" and not (isinstance(threshold, int | float) and 0 < threshold < 1):
        raise ValueError(f"{where}: threshold must be a number in (0, 1), got {threshold!r}")
    margin = claim.get("margin", DEFAULT_MARGIN)
    if kind == "compare" and not (isinstance(margin, int | float) and margin >= 0):
        raise ValueError(f"{where}: margin must be a non-negative number, got {margin!r}")


def _check_onset_metric(claim: Mapping[str, Any], where: str) -> None:
    """An onset claim names its onset metric; no other claim names one."""
    metric = claim.get("onset_metric")
    if claim["quantity"] != ONSET:
        if "onset_metric" in claim:
            raise ValueError(f"{where}: onset_metric is for quantity {ONSET!r}, not "
                             f"{claim['quantity']!r}")
        return
    if metric is None:
        raise ValueError(f"{where}: missing key 'onset_metric' (quantity {ONSET!r} names the "
                         f"onset it is judged on: one of {ONSET_METRICS})")
    if metric not in ONSET_METRICS:
        raise ValueError(f"{where}: onset_metric must be one of {ONSET_METRICS}, got {metric!r}")
