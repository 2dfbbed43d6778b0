"""The stages' params: each stage takes what its outputs depend on, and nothing else."""

from __future__ import annotations

from pathlib import Path

import pytest

from mcng.pipeline.config import load_config, merge
from mcng.pipeline.stages import STAGE_PARAMS, stage_params, stage_reads

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def config() -> dict:
    return load_config([REPO / "config/config.yaml"])


def changed_stages(config: dict, overlay: dict) -> set[tuple[str, str | None]]:
    """The (stage, part) pairs whose params an overlay changes."""
    edited = merge(config, overlay)
    parts = {"train_gas": list(config["nets"]), "magnification_cases": ["literal", "smoothed"]}
    return {(stage, part) for stage in STAGE_PARAMS for part in parts.get(stage, [None])
            if stage_params(config, stage, part) != stage_params(edited, stage, part)}


def test_a_reward_edit_reaches_only_the_stages_that_evaluate_steps(config):
    assert changed_stages(config, {"reward": {"collision": -2.0}}) == {
        ("train_sensorimotor", None), ("trials", None)}


def test_the_control_bound_reaches_only_the_controlled_nets_and_the_theory_check(config):
    assert changed_stages(config, {"gas": {"eps_max": 0.8}}) == {
        ("train_gas", net) for net in config["nets"] if net != "ng"} | {
        ("magnification_cases", "literal"), ("magnification_cases", "smoothed")}


def test_a_schedule_edit_reaches_every_net(config):
    assert changed_stages(config, {"gas": {"eps_final": 0.01}}) >= {
        ("train_gas", net) for net in config["nets"]}


def test_the_world_stages_read_the_scenario_file(config):
    # A file is an input, not a param; the sensitivity plan compares it all the same.
    assert stage_reads(config, "collect")["scenario"] == config["scenario"]
    assert "scenario" not in stage_params(config, "collect")
