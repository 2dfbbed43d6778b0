"""Every behavioural claim can fail: a deliberately bad policy or map makes it "not supported".

For each claim of ``data/paper/behaviour_claims.yaml`` a case in :data:`CASES` assigns the nets
a scripted policy (and, for the representation claim, a map), drives them through the real
trial runner (:func:`mcng.experiment.trials.run_trial_set` in :class:`KheperaEnv`) from the
paper scenario's starts, measures the trials as the behaviour stage does and judges the claim:
the bad case must come out "not supported", the good case "supported".  A claim is judged on
the sides it names, with the trials' lengths of the default config (the safe trials by
:func:`mcng.experiment.approach.safe_trial_steps`): a claim that no policy can fail, because the
trials are too short for a wrong command to collide, fails here.  A claim added to the file
without a case fails :func:`test_every_claim_has_a_case`.

The policies are scripted, so every seed has the same trials; the seeds stand for ten
replications of the same (bad or good) net.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from test_paper_scene import left_route, turn_away_from

from mcng.experiment.approach import safe_trial_steps, straight_run
from mcng.experiment.behaviour import (
    claim_verdicts,
    free_space_assemblies,
    load_claims,
    trial_metrics_frame,
)
from mcng.experiment.trials import run_trial_set
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED
from mcng.pipeline.config import load_config
from mcng.world.commands import LEFT, RIGHT, STRAIGHT
from mcng.world.env import KheperaEnv

REPO = Path(__file__).resolve().parents[2]
CLAIMS = {claim["id"]: claim
          for claim in load_claims(REPO / "data" / "paper" / "behaviour_claims.yaml")}
CONFIG = load_config([REPO / "config" / "config.yaml"])
N_SEEDS = 10

# What each policy commands, per side (then straight).  "avoid" is the paper scene's avoidance
# in time (tests/unit/test_paper_scene.py: it reaches the goal line), from a safe start five
# steps straight, then circling right (clear of everything); "late" turns away from the right
# start's wall at step 10, the last that clears it (and late from the left); "spin" always
# turns left, which collides between the obstacles B1 and C3.
POLICIES = {
    "straight": {"left": [], "right": [], "safe": []},
    "avoid": {"left": left_route(1), "right": turn_away_from(7),
              "safe": [STRAIGHT] * 5 + [RIGHT] * 500},
    "late": {"left": left_route(7), "right": turn_away_from(10)},
    "spin": dict.fromkeys(("left", "right", "safe"), [LEFT] * 500),
}
# Maps of one assembly: its prototype sees yellow everywhere (codes no free space) or nowhere.
MAPS = {"wall": 1.0, "free": 0.0}


@dataclass(frozen=True)
class Case:
    """Per net a policy, optionally ``policy/map``: the bad setups (each must make the claim
    "not supported") and the good one ("supported"; None where none is given)."""

    bad: tuple[dict[str, str], ...]
    good: dict[str, str] | None = field(default=None)


def swap(bad: dict[str, str], good_policies: dict[str, str]) -> Case:
    return Case((bad,), good_policies)


def collides(nets: tuple[str, ...], bad: str, good: str) -> Case:
    """A claim on some nets' collisions: ``bad`` for each of them, or ``good``."""
    return Case(({net: bad for net in nets},), {net: good for net in nets})


def compare(nets: tuple[str, ...], reference: tuple[str, ...], low: str, high: str,
            direction: str) -> Case:
    """A comparison: the bad case puts the group where the claim says it is not (``high``
    for a claim of 'less'), the reference on the other side."""
    group_bad, ref_bad = (high, low) if direction == "less" else (low, high)
    bad = {**{net: ref_bad for net in reference}, **{net: group_bad for net in nets}}
    good = {**{net: group_bad for net in reference}, **{net: ref_bad for net in nets}}
    return Case((bad,), good)


CONTROLLED = ("mcng1", "mcng2")
CASES: dict[str, Case] = {
    "ng_collides_right": collides(("ng",), bad="avoid", good="straight"),
    "mcng1_avoids_right": collides(("mcng1",), bad="straight", good="avoid"),
    "mcng1_collides_less_than_ng_right": compare(("mcng1",), ("ng",), "avoid", "straight",
                                                 "less"),
    "mcng1_avoids_earlier_than_ng_right": compare(("mcng1",), ("ng",), "avoid", "late", "less"),
    "mcng2_collides_both_starts": collides(("mcng2",), bad="avoid", good="straight"),
    "mcng2_turns_rarely": compare(("mcng2",), ("ng", "mcng1"), "straight", "spin", "less"),
    "mcng2_avoids_later_than_mcng1_right": compare(("mcng2",), ("mcng1",), "avoid", "late",
                                                   "greater"),
    "controlled_less_curved": compare(CONTROLLED, ("ng",), "straight", "spin", "less"),
    "controlled_better_evaluated": compare(CONTROLLED, ("ng",), "straight", "avoid", "greater"),
    "controlled_fewer_collisions": compare(CONTROLLED, ("ng",), "avoid", "straight", "less"),
    "mcng1_less_curved": compare(("mcng1",), ("ng",), "straight", "spin", "less"),
    "mcng1_better_evaluated": compare(("mcng1",), ("ng",), "straight", "avoid", "greater"),
    "mcng1_fewer_collisions": compare(("mcng1",), ("ng",), "avoid", "straight", "less"),
    "mcng2_less_curved": compare(("mcng2",), ("ng",), "straight", "spin", "less"),
    "mcng2_better_evaluated": compare(("mcng2",), ("ng",), "straight", "avoid", "greater"),
    "mcng2_fewer_collisions": compare(("mcng2",), ("ng",), "avoid", "straight", "less"),
    "ng_passes_left": collides(("ng",), bad="straight", good="avoid"),
    "mcng1_passes_left": collides(("mcng1",), bad="straight", good="avoid"),
    # One net that keeps straight, or one that circles, is enough to fail "all nets".
    "safe_situations_collision_free": Case(
        ({"ng": "straight", "mcng1": "avoid", "mcng2": "avoid"},
         {"ng": "avoid", "mcng1": "avoid", "mcng2": "spin"}),
        {"ng": "avoid", "mcng1": "avoid", "mcng2": "avoid"}),
    # A bad map: mcNG2's only assembly codes the wall, the others' code free space.
    "mcng2_codes_the_wall_as_free_space_right": compare(
        ("mcng2",), ("ng", "mcng1"), "straight/wall", "straight/free", "greater"),
}


class Scripted:
    """Stands in for a trained architecture: plays ``commands``, then drives straight."""

    def __init__(self, commands: list[int]) -> None:
        self.commands, self.calls = list(commands), 0

    def select_reactive(self, assembly: int, depth: int = 1) -> int:
        command = self.commands[self.calls] if self.calls < len(self.commands) else STRAIGHT
        self.calls += 1
        return command


@functools.cache
def env() -> KheperaEnv:
    return KheperaEnv(terminate_on_collision=True, robot=CONFIG["robot"])


def robot() -> dict[str, float]:
    return {"step_length": CONFIG["robot"]["step_length"],
            "radius": CONFIG["robot"]["body_diameter"] / 2.0,
            "turn_deg": CONFIG["robot"]["turn_deg"]}


def starts(side: str) -> np.ndarray:
    scenario = env().scenario
    poses = scenario.safe_starts if side == "safe" else {side: scenario.starts[side]}
    return np.array(list(poses.values()), dtype=float)


def max_steps(side: str) -> int:
    if side != "safe":
        return CONFIG["trials"]["max_steps"]
    return safe_trial_steps(env().scenario, robot()["step_length"], robot()["radius"],
                            CONFIG["trials"]["safe_margin"])


@functools.cache
def policy_trials(policy: str, side: str) -> pd.DataFrame:
    """The policy's trials from the side's starts (the nominal start, or every safe start)."""
    frames = []
    for start, pose in enumerate(starts(side)):
        # A fresh script per trial: the stand-in counts the commands of one trial.
        frame = run_trial_set(env(), Scripted(POLICIES[policy][side]), lambda _obs, _pose: 0,
                              {side: pose[None]}, max_steps(side), seed=start)
        frames.append(frame.assign(start=start))
    return pd.concat(frames, ignore_index=True)


@functools.cache
def policy_metrics(setup: str, side: str) -> pd.DataFrame:
    """Trial metrics of ``policy`` or ``policy/map`` from ``side``, as the behaviour stage
    measures them (keys net and seed to be set by the caller)."""
    policy, _, map_name = setup.partition("/")
    trials = policy_trials(policy, side).assign(net="net", seed=0)
    free_space = None
    if map_name:
        fields = [f["azimuth_deg"] for f in CONFIG["camera"]["receptive_fields"]]
        prototype = np.full((1, len(fields)), MAPS[map_name])
        free_space = {(0, "net"): free_space_assemblies(
            prototype, fields, CONFIG["behaviour"]["free_space_front_max"])}
    return trial_metrics_frame(trials, env().scenario, robot(), free_space,
                               CONFIG["behaviour"]["near"], CONFIG["behaviour"]["onset_turns"])


def metrics_of(setup: dict[str, str], sides: list[str]) -> pd.DataFrame:
    """Every net's trials of ``setup`` in every seed."""
    return pd.concat([policy_metrics(policy, side).assign(net=net, seed=seed)
                      for net, policy in setup.items() for side in sides
                      for seed in range(N_SEEDS)], ignore_index=True)


def verdict_of(claim_id: str, setup: dict[str, str]) -> str:
    claim = CLAIMS[claim_id]
    out = claim_verdicts(metrics_of(setup, claim["sides"]), [claim], n_bootstrap=200)
    return out["verdict"].iloc[0]


def test_every_claim_has_a_case():
    """A claim added to the claims file needs a case here; a case of a removed claim goes."""
    assert sorted(CASES) == sorted(CLAIMS)


def test_every_case_sets_every_net_the_claim_names():
    for claim_id, case in CASES.items():
        claim = CLAIMS[claim_id]
        named = set(claim["nets"]) | set(claim.get("reference", []))
        for setup in (*case.bad, *((case.good,) if case.good else ())):
            assert named <= set(setup), claim_id


@pytest.mark.parametrize("claim_id", sorted(CLAIMS))
def test_a_bad_policy_or_map_fails_the_claim(claim_id):
    if claim_id not in CASES:
        pytest.fail(f"claim {claim_id!r} has no can-fail case in CASES")
    for setup in CASES[claim_id].bad:
        assert verdict_of(claim_id, setup) == NOT_SUPPORTED, setup


@pytest.mark.parametrize("claim_id", sorted(c for c in CASES if CASES[c].good is not None))
def test_a_good_policy_or_map_supports_the_claim(claim_id):
    assert verdict_of(claim_id, CASES[claim_id].good) == SUPPORTED


def test_driving_straight_collides_in_every_safe_trial():
    """The safe trials outlast the straight run from every safe start: the always-straight
    policy collides in each, at the step the kinematics predict; circling collides between
    the obstacles; the good policy of the safe case collides nowhere."""
    radius, step = robot()["radius"], robot()["step_length"]
    straight = policy_metrics("straight", "safe")
    assert straight["collided"].all() and len(straight) == len(env().scenario.safe_starts)
    expected = [straight_run(env().scenario, tuple(pose), step, radius, 500).steps
                for pose in starts("safe")]
    assert straight["steps"].tolist() == expected
    assert max(expected) < max_steps("safe")
    assert policy_metrics("spin", "safe")["collided"].any()
    avoid = policy_metrics("avoid", "safe")
    assert not avoid["collided"].any() and (avoid["steps"] == max_steps("safe")).all()
