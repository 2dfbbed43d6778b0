"""The onset of an avoidance: the first turn, the first turn away, and the heading-based onset
(a net turn of ``behaviour.onset_turns`` steps away); which one a claim uses is stated in the
claims file and checked when it loads."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from test_approach import RADIUS, STEP, arena, trial
from test_paper_scene import drive

from mcng.experiment.approach import first_avoidance_step, heading_onset_step, straight_run
from mcng.experiment.behaviour import (
    ONSET_TURNS,
    behaviour_table,
    check_claim,
    claim_verdicts,
    load_claims,
    trial_metrics_frame,
)
from mcng.experiment.claims import ONSET, ONSET_METRICS
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED
from mcng.pipeline.config import load_config
from mcng.world.commands import LEFT, RIGHT, STRAIGHT
from mcng.world.scenario import default_scenario_path, load_scenario

REPO = Path(__file__).resolve().parents[2]
CLAIMS = REPO / "data" / "paper" / "behaviour_claims.yaml"
TURN = math.radians(12.0)
# Heading 120 deg towards the top wall, 30 deg off its face (straight up), as the paper scene's
# right start: turning left is away from the wall, turning right towards it.
WALL = (0.9, 0.5, math.radians(120.0))


def run_from(start):
    return straight_run(arena(), start, STEP, RADIUS, 100)


def test_a_twitch_is_a_first_avoidance_but_not_an_onset():
    """A left twitch corrected at once counts as the first turn away; the heading-based onset
    waits for three turns of heading away (steps 4, 5 and 6)."""
    frame = trial([LEFT, RIGHT, STRAIGHT, LEFT, LEFT, LEFT, STRAIGHT])
    run = run_from((0.2, 0.4, 0.0))
    assert run.face == pytest.approx(0.0)
    assert first_avoidance_step(frame, run) == 1.0
    assert heading_onset_step(frame, run, 3, TURN) == 6.0
    assert heading_onset_step(frame, run, 1, TURN) == 1.0


def test_with_the_face_dead_ahead_either_direction_is_away():
    frame = trial([RIGHT, RIGHT, RIGHT, STRAIGHT])
    assert heading_onset_step(frame, run_from((0.2, 0.4, 0.0)), 3, TURN) == 3.0


def test_a_turn_towards_the_face_undoes_a_turn_away():
    """Approaching the wall 30 deg off its face: a right turn (towards) then four left turns
    (away) make three turns away at step 5, not at step 4 where the third left turn is."""
    run = run_from(WALL)
    assert run.hit == "the top wall" and run.face == pytest.approx(math.pi / 2)
    frame = trial([RIGHT, LEFT, LEFT, LEFT, LEFT, STRAIGHT], start=WALL)
    assert heading_onset_step(frame, run, 3, TURN) == 5.0
    # Turning towards the wall is never an onset, however long (until the first approach ends).
    assert np.isnan(heading_onset_step(trial([RIGHT] * 4 + [STRAIGHT] * 4, start=WALL), run,
                                       3, TURN))


def test_no_onset_without_enough_turns_away_on_the_first_approach():
    run = run_from(WALL)
    assert np.isnan(heading_onset_step(trial([STRAIGHT] * 8, start=WALL), run, 3, TURN))
    assert np.isnan(heading_onset_step(trial([LEFT, LEFT, STRAIGHT], start=WALL), run, 3, TURN))
    # Turns after the robot came level with the hit point are a new approach.
    late = trial([STRAIGHT] * 20 + [LEFT] * 3, start=(0.2, 0.4, 0.0))
    assert np.isnan(heading_onset_step(late, run_from((0.2, 0.4, 0.0)), 3, TURN))
    with pytest.raises(ValueError, match="turns must be at least 1"):
        heading_onset_step(trial([LEFT], start=WALL), run, 0, TURN)


def test_the_trial_metrics_and_the_behaviour_tables_carry_all_three_onsets():
    frame = trial([LEFT, RIGHT, STRAIGHT, LEFT, LEFT, LEFT, STRAIGHT])
    trials = pd.concat([frame.assign(net=net, side="s", seed=0, start=0, reward=0.5,
                                     goal_reached=False)
                        for net in ("ng", "mcng1")], ignore_index=True)
    metrics = trial_metrics_frame(trials, arena(), {"step_length": STEP, "radius": RADIUS},
                                  onset_turns=3)
    assert metrics[["first_turn_step", "first_avoidance_step", "heading_onset_step"]] \
        .values.tolist() == [[1.0, 1.0, 6.0]] * 2
    table = behaviour_table(metrics)
    assert table["median_first_turn_step"].tolist() == [1.0, 1.0]
    assert table["median_heading_onset_step"].tolist() == [6.0, 6.0]
    assert table["n_no_heading_onset"].tolist() == [0, 0]


def test_the_default_onset_is_the_smallest_net_turn_that_clears_c1_late():
    """behaviour.onset_turns (3): from the paper scene's left start, that many left turns begun
    at step 7 (the last step from which the scene's avoidance clears C1) pass C1, one turn fewer
    does not.  The library's default is the config's."""
    config = load_config([REPO / "config" / "config.yaml"])
    turns = config["behaviour"]["onset_turns"]
    assert ONSET_TURNS == turns
    scene = load_scenario(default_scenario_path())

    def hits_c1(n_turns):
        step, _, what = drive(scene, "left", [STRAIGHT] * 6 + [LEFT] * n_turns + [STRAIGHT] * 40)
        return step is not None and what == "obstacle cylinder 'C1'"

    assert not hits_c1(turns) and hits_c1(turns - 1)


# ---------------------------------------------------------------------- the claims file


def onset_claim(**changes):
    claim = {"id": "onset_claim", "kind": "compare", "quantity": ONSET,
             "onset_metric": "heading_onset_step", "nets": ["mcng1"], "reference": ["ng"],
             "sides": ["right"], "direction": "less", "margin": 0.1}
    claim.update(changes)
    return {k: v for k, v in claim.items() if v is not None}


@pytest.mark.parametrize(("claim", "message"), [
    (onset_claim(onset_metric=None), "claim 'onset_claim': missing key 'onset_metric'"),
    (onset_claim(onset_metric="first_wobble_step"),
     "claim 'onset_claim': onset_metric must be one of .* got 'first_wobble_step'"),
    (onset_claim(quantity="curvature"),
     "claim 'onset_claim': onset_metric is for quantity 'onset', not 'curvature'"),
    # An onset is reached through the stated field only.
    (onset_claim(quantity="first_avoidance_step", onset_metric=None),
     "claim 'onset_claim': quantity must be one of"),
    (onset_claim(kind="rate", reference=None, margin=None, threshold=0.5),
     "claim 'onset_claim': unknown key 'onset_metric' for kind 'rate'"),
])
def test_an_onset_claim_must_name_a_known_onset_metric(claim, message):
    with pytest.raises(ValueError, match=message):
        check_claim(claim)


def test_the_paper_onset_claims_state_the_heading_onset():
    """The two claims on when the avoidance starts name their metric in the file."""
    claims = {c["id"]: c for c in load_claims(CLAIMS)}
    onset = {i for i, c in claims.items() if c["quantity"] == ONSET}
    assert onset == {"mcng1_avoids_earlier_than_ng_right", "mcng2_avoids_later_than_mcng1_right"}
    assert {claims[i]["onset_metric"] for i in onset} == {"heading_onset_step"}
    assert set(ONSET_METRICS) == {"first_turn_step", "first_avoidance_step",
                                  "heading_onset_step"}


@pytest.mark.parametrize(("metric", "expected"), [("first_avoidance_step", SUPPORTED),
                                                  ("heading_onset_step", NOT_SUPPORTED)])
def test_the_verdict_is_on_the_stated_metric(metric, expected):
    """mcNG1 twitches earlier than NG in every seed but turns away later: the verdict on "mcNG1
    avoids earlier" follows the metric the claim names."""
    rows = []
    for seed in range(8):
        rows += [{"net": "mcng1", "side": "right", "seed": seed, "start": 0,
                  "first_avoidance_step": 2.0, "heading_onset_step": 12.0 + seed % 2},
                 {"net": "ng", "side": "right", "seed": seed, "start": 0,
                  "first_avoidance_step": 9.0, "heading_onset_step": 10.0}]
    out = claim_verdicts(pd.DataFrame(rows), [onset_claim(onset_metric=metric)], n_bootstrap=200)
    assert out["verdict"].iloc[0] == expected
    assert metric in out["test"].iloc[0]
