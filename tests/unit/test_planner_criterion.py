"""The planner's depth by the rule on the scene alone: the default config's depth is the rule's,
the rule can fail, and its table is the declared one."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from mcng.common.io import write_columns_csv
from mcng.experiment.planner_criterion import (
    CRITERION_COLUMNS,
    CriterionResult,
    chosen_depth,
    criterion_columns,
    criterion_starts,
    planner_criterion,
)
from mcng.experiment.trials import chosen_trial_columns, seed_trial_starts, trial_endings
from mcng.pipeline.config import load_config
from mcng.report.checks import table_problems
from mcng.world.env import KheperaEnv
from mcng.world.perfect_planner import PerfectPlanner
from mcng.world.scenario import load_scenario

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def config() -> dict:
    return load_config([REPO / "config/config.yaml"])


def run(config: dict, depth: int) -> CriterionResult:
    return planner_criterion(load_scenario(REPO / config["scenario"]), config["robot"],
                             config["reward"], config["sensorimotor"]["discount"],
                             config["trials"], config["seeds"], max_depth=depth)


def nominal_collisions(config: dict, depth: int) -> np.ndarray:
    """Whether the perfect planner at ``depth`` collides from the left and the right start."""
    env = KheperaEnv(REPO / config["scenario"], robot=config["robot"], reward=config["reward"],
                     blind=True)
    planner = PerfectPlanner(env.scenario, config["robot"], config["reward"],
                             config["sensorimotor"]["discount"], depth)
    starts = {side: np.array([env.scenario.starts[side]]) for side in ("left", "right")}
    columns = chosen_trial_columns(env, lambda _s, info: planner.select(info["pose"]),
                                   lambda _view, _pose: -1, starts, config["trials"]["max_steps"])
    return trial_endings(columns)[0]


def test_the_configured_depth_is_the_criterions(config):
    """config/config.yaml's sensorimotor.depth is exactly the depth the rule gives on the
    default scenario and config: editing the depth, or the scenario, robot, reward, discount,
    trials or seeds so that the rule gives another, fails here.  (The rule's whole run, depth 1
    up to the chosen one over every seed's starts: the slowest unit test.)"""
    result = run(config, depth=12)
    assert result.depth == config["sensorimotor"]["depth"]
    below = [row for row in result.rows if row["depth"] == result.depth - 1]
    assert sum(row["avoidable_collisions"] for row in below) > 0


def test_the_perfect_planner_at_the_configured_depth_gets_through_from_the_nominal_starts(
        config):
    """From both nominal starts, the perfect planner at the configured depth does not collide,
    and at depth 1 (the footnote's one-step rule) it does from both: the rule can fail."""
    assert not nominal_collisions(config, config["sensorimotor"]["depth"]).any()
    assert nominal_collisions(config, 1).all()


def test_the_starts_are_the_trials_stages(config):
    """The rule's starts per side are the nominal start, then each seed's jittered starts as
    the trials stage draws them for that seed (the same function, the same stream)."""
    scenario = load_scenario(REPO / config["scenario"])
    jitter = config["trials"]["jitter"]
    starts = criterion_starts(scenario, jitter, 0.0275, [3, 5])
    for side in ("left", "right"):
        three, five = (seed_trial_starts(scenario, jitter, 0.0275, seed)[side] for seed in (3, 5))
        np.testing.assert_array_equal(starts[side], np.vstack([three, five[1:]]))
        assert len(starts[side]) == 1 + 2 * jitter["per_side"]


def test_the_table_has_the_declared_schema_and_gives_the_chosen_depth(config, tmp_path):
    """The stage's table, from a short run (two depths, one seed, three jittered starts per
    side), has the columns and types workflow/schemas/tables.yaml declares, and the depth read
    back from it is the one the run chose (None here: no depth of two passes)."""
    small = {**config, "seeds": [0],
             "trials": {**config["trials"], "max_steps": 40,
                        "jitter": {**config["trials"]["jitter"], "per_side": 3}}}
    result = run(small, depth=2)
    assert [row["depth"] for row in result.rows] == [1, 1, 2, 2]
    tables = tmp_path / "tables"
    tables.mkdir()
    write_columns_csv(tables / "planner_criterion.csv", criterion_columns(result))
    schema = yaml.safe_load((REPO / "workflow/schemas/tables.yaml").read_text())
    only = {"tables": {"planner_criterion": schema["tables"]["planner_criterion"]}}
    assert list(only["tables"]["planner_criterion"]["columns"]) == list(CRITERION_COLUMNS)
    (tmp_path / "schema.yaml").write_text(yaml.safe_dump(only))
    assert table_problems(tables, tmp_path / "schema.yaml") == []
    assert chosen_depth(result.rows) is None is result.depth


def test_the_chosen_depth_is_the_smallest_without_an_avoidable_collision():
    """A depth passes when no side has a collision from a start that was not lost; a lost
    start's collision does not count; the smallest passing depth is chosen, not the last."""
    def row(depth, side, avoidable, collisions):
        return {"depth": depth, "side": side, "avoidable_collisions": avoidable,
                "collisions": collisions}
    rows = [row(1, "left", 3, 3), row(1, "right", 0, 1), row(2, "left", 0, 0),
            row(2, "right", 0, 2), row(3, "left", 1, 1), row(3, "right", 0, 0),
            row(4, "left", 0, 0), row(4, "right", 0, 0)]
    assert chosen_depth(rows) == 2
    assert chosen_depth(rows[:2]) is None
