"""The stages' params: each stage takes what its outputs depend on, and nothing else."""

from __future__ import annotations

from pathlib import Path

import pytest

from mcng.pipeline.config import gas_nets, load_config, merge
from mcng.pipeline.stages import STAGE_PARAMS, stage_params, stage_reads

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def config() -> dict:
    return load_config([REPO / "config/config.yaml"])


def changed_stages(config: dict, overlay: dict) -> set[tuple[str, str | None]]:
    """The (stage, part) pairs whose params an overlay changes."""
    edited = merge(config, overlay)
    parts = {"magnification_cases": ["literal", "smoothed"]}
    return {(stage, part) for stage in STAGE_PARAMS for part in parts.get(stage, [None])
            if stage_params(config, stage, part) != stage_params(edited, stage, part)}


def test_a_reward_edit_reaches_only_the_stages_that_evaluate_steps(config):
    assert changed_stages(config, {"reward": {"collision": -2.0}}) == {
        ("train_sensorimotor", None), ("trials", None), ("planner_criterion", None)}


def test_no_net_and_not_the_depth_reach_the_planner_criterion(config):
    """The planner's depth is fixed on the scene alone: an edit of a net, of the learning or of
    the configured depth it is compared with does not rerun it (nor does the camera, which the
    perfect planner does not read)."""
    for overlay in ({"nets": {"ng": {"steps": 1000}}}, {"sensorimotor": {"depth": 3}},
                    {"sensorimotor": {"online_steps": 10}}, {"camera": {"noise_std": 1.0}},
                    {"trials": {"safe_steps": 5}}):
        assert ("planner_criterion", None) not in changed_stages(config, overlay), overlay
    assert ("planner_criterion", None) in changed_stages(config, {"seeds": [0, 1]})
    assert ("planner_criterion", None) in changed_stages(
        config, {"sensorimotor": {"discount": 0.8}})


def net_settings_changed(config: dict, overlay: dict) -> set[str]:
    """The nets whose settings in the gas job's params an overlay changes."""
    before = stage_params(config, "train_gas")["settings"]
    after = stage_params(merge(config, overlay), "train_gas")["settings"]
    return {net for net in before if before[net] != after[net]}


def test_the_control_bound_reaches_only_the_controlled_nets_and_the_theory_check(config):
    assert changed_stages(config, {"gas": {"eps_max": 0.8}}) == {
        ("train_gas", None), ("magnification_cases", "literal"),
        ("magnification_cases", "smoothed")}
    # Within the seed's gas job, a plain NG's settings hold none of the control's constants.
    assert net_settings_changed(config, {"gas": {"eps_max": 0.8}}) == set(gas_nets(config)) - {"ng"}


def test_a_schedule_edit_reaches_every_net(config):
    assert net_settings_changed(config, {"gas": {"eps_final": 0.01}}) == set(gas_nets(config))


def test_the_world_stages_read_the_scenario_file(config):
    # A file is an input, not a param; the sensitivity plan compares it all the same.
    assert stage_reads(config, "collect")["scenario"] == config["scenario"]
    assert "scenario" not in stage_params(config, "collect")
