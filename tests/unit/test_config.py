"""Configuration loading and validation (the workflow refuses what these refuse)."""

from pathlib import Path

import pytest
import yaml
from bad_configs import BAD_EDITS, BAD_IDS

from mcng.pipeline.config import (
    ConfigError,
    load_config,
    merge,
    net_settings,
    plain_counterparts,
    theory_check_gas_settings,
    validate_config,
)

REPO = Path(__file__).resolve().parents[2]
SCHEMA = REPO / "workflow/schemas/config.schema.yaml"


@pytest.fixture
def config():
    return load_config([REPO / "config/config.yaml"])


def test_default_and_small_configs_are_valid(config):
    validate_config(config, SCHEMA, root=REPO)
    small = load_config([REPO / "config/config.yaml", REPO / "config/small.yaml"])
    validate_config(small, SCHEMA, root=REPO)
    assert small["seeds"] == [0, 1]
    assert small["nets"]["mcng2"]["steps"] < config["nets"]["mcng2"]["steps"]
    assert small["robot"] == config["robot"]  # overlay keeps what it does not name


def test_merge_is_deep_and_does_not_alias():
    base = {"a": {"b": 1, "c": [1]}, "d": 2}
    merged = merge(base, {"a": {"b": 3}})
    assert merged == {"a": {"b": 3, "c": [1]}, "d": 2}
    merged["a"]["c"].append(2)
    assert base["a"]["c"] == [1]




@pytest.mark.parametrize(("kind", "edit", "key"), BAD_EDITS, ids=BAD_IDS)
def test_bad_configs_are_refused_naming_the_key(config, kind, edit, key):
    edit(config)
    with pytest.raises(ConfigError) as raised:
        validate_config(config, SCHEMA, root=REPO)
    assert key in str(raised.value)


def test_all_problems_are_reported_together(config):
    config["collect"]["transitions"] = 0
    config["trials"]["max_steps"] = "x"
    with pytest.raises(ConfigError, match=r"2 problem\(s\)") as raised:
        validate_config(config, SCHEMA, root=REPO)
    assert "collect.transitions" in str(raised.value)
    assert "trials.max_steps" in str(raised.value)


def test_invalid_scenario_file_is_refused(config, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"arena": "nonsense"}))
    config["scenario"] = str(bad)
    with pytest.raises(ConfigError, match=r"scenario: .* is not a valid scenario"):
        validate_config(config, SCHEMA, root="/")


def test_net_settings_override_shared_gas_settings(config):
    config["nets"]["mcng2"]["eps_max"] = 0.5
    settings = net_settings(config, "mcng2")
    assert settings["eps_max"] == 0.5
    assert settings["lambda_initial"] == config["gas"]["lambda_initial"]
    assert settings["lambda_initial"] == net_settings(config, "ng")["lambda_initial"]
    with pytest.raises(ConfigError, match=r"nets\.nope"):
        net_settings(config, "nope")


def test_a_rule_setting_reaches_only_that_rules_nets(config):
    """gas.eps0 is the literal rule's: the other nets do not get it (nor rerun on its edit)."""
    assert net_settings(config, "mcng1")["eps0"] == config["gas"]["eps0"]
    for net in ("ng", "mcng1_smoothed"):
        assert "eps0" not in net_settings(config, net)
    # eps_max bounds a controlled rate: a plain Neural Gas does not read it (nor rerun on it).
    for net in ("mcng1", "mcng1_smoothed"):
        assert net_settings(config, net)["eps_max"] == config["gas"]["eps_max"]
    assert "eps_max" not in net_settings(config, "ng")
    assert net_settings(config, "mcng2_smoothed")["lambda_final"] == 1.0
    assert net_settings(config, "mcng2")["lambda_final"] == config["gas"]["lambda_final"]


def test_the_theory_check_takes_the_schedule_but_its_end_and_its_rules_settings(config):
    gas = config["gas"]
    schedule = {key: gas[key] for key in ("lambda_initial", "eps_initial", "eps_final",
                                          "eps_max")}
    assert theory_check_gas_settings(config, "smoothed") == schedule
    assert theory_check_gas_settings(config, "literal") == {**schedule, "eps0": gas["eps0"]}


def test_build_gas_takes_m_and_d_eff_from_the_dimension(config):
    from mcng.learning.nets import build_gas, needs_dimension

    ng = build_gas(net_settings(config, "ng"), None, 0)
    assert ng.control == "none" and ng.m == 0.0 and ng.d_eff is None
    assert not needs_dimension(net_settings(config, "ng"))
    literal = build_gas(net_settings(config, "mcng1"), 4.0, 0)
    assert literal.control == "literal" and literal.m == 0.5 and literal.d_eff == 4.0
    explicit = build_gas({**net_settings(config, "mcng1_smoothed"), "m": 1.5}, 4.0, 0)
    assert explicit.control == "smoothed" and explicit.m == 1.5
    with pytest.raises(ValueError, match="d_GP"):
        build_gas(net_settings(config, "mcng2"), None, 0)


def test_cramped_overlay_selects_the_first_arena(config):
    cramped = load_config([REPO / "config/config.yaml", REPO / "config/cramped.yaml"])
    validate_config(cramped, SCHEMA, root=REPO)
    assert config["scenario"] == "data/scenarios/paper.yaml"
    assert cramped["scenario"] == "data/scenarios/cramped.yaml"
    assert {k: v for k, v in cramped.items() if k != "scenario"} == {
        k: v for k, v in config.items() if k != "scenario"}


def test_every_controlled_net_is_compared_with_the_plain_net_of_its_size(config):
    assert plain_counterparts(config) == {"ng": None, "mcng1": "ng", "mcng2": "ng",
                                          "mcng1_smoothed": "ng", "mcng2_smoothed": "ng"}
    config["sweep"]["n_units"] = [10]
    assert plain_counterparts(config)["mcng2_n10"] == "ng_n10"
    config["nets"]["mcng3"] = {"n_units": 40, "steps": 10, "control": "smoothed"}
    config["sweep"]["n_units"] = []
    with pytest.raises(ConfigError, match=r"nets\.mcng3: no plain net with n_units = 40"):
        plain_counterparts(config)


def test_the_acting_nets_are_those_that_learn_while_acting(config):
    """Guards acting_nets: the nets whose settings say ``learning: acting``, in the config's
    order, and none in the paper's run (fails if a closed-set net or a net merely naming a
    ``closed`` counterpart were counted)."""
    from mcng.pipeline.config import acting_nets

    assert acting_nets(config) == []
    config["nets"]["mcng1_acting"] = {"n_units": 30, "control": "literal", "learning": "acting",
                                      "closed": "mcng1"}
    config["nets"]["odd"] = {"n_units": 30, "control": "none", "closed": "ng"}
    config["nets"]["ng_acting"] = {"n_units": 30, "control": "none", "learning": "acting",
                                   "closed": "ng"}
    assert acting_nets(config) == ["mcng1_acting", "ng_acting"]


def test_the_schemas_rules_are_the_registrys_gas_kinds():
    """Guards the seam: the schema's ``control`` enum and mcng.learning.kinds.NET_KINDS name the
    same gas rules, and its ``learning`` enum the ways a gas learns, so a kind added to one and
    not the other is caught here."""
    from mcng.learning.kinds import LEARNING, NET_KINDS
    from mcng.pipeline.config import load_schema

    gas_branch = load_schema(SCHEMA)["properties"]["nets"]["additionalProperties"]["allOf"][1]
    enum = gas_branch["then"]["properties"]["control"]["enum"]
    assert enum == [name for name, kind in NET_KINDS.items()
                    if kind.gas and name not in LEARNING]
    assert gas_branch["then"]["properties"]["learning"]["enum"] == list(LEARNING)


@pytest.mark.parametrize("overlays", [["beyond.yaml"], ["small.yaml", "beyond.yaml"]])
def test_the_beyond_overlay_is_valid_and_adds_its_nets_only(config, overlays):
    """Guards config/beyond.yaml: valid on the default and the small config, the paper's nets
    unchanged, the utility net compared with NG, and an acting net beside each of NG and
    mcNG1, the controlled one calibrating on as many views as d_GP is estimated from."""
    from mcng.pipeline.config import acting_nets, acting_settings

    beyond = load_config([REPO / "config/config.yaml", *(REPO / "config" / o for o in overlays)])
    validate_config(beyond, SCHEMA, root=REPO)
    base = load_config([REPO / "config/config.yaml", *(REPO / "config" / o
                                                       for o in overlays[:-1])])
    added = {"utility", *acting_nets(beyond)}
    assert {net: s for net, s in beyond["nets"].items() if net not in added} == base["nets"]
    assert {beyond["nets"][net]["closed"] for net in acting_nets(beyond)} == {"ng", "mcng1"}
    assert acting_settings(beyond, "mcng1_acting")["calibration_steps"] == (
        beyond["dimension"]["max_points"])
    assert plain_counterparts(beyond)["utility"] == "ng"
    assert net_settings(beyond, "utility")["eps_max"] == config["gas"]["eps_max"]


def test_the_acting_choices_overlay_adds_two_acting_nets_to_beyond_and_nothing_else():
    """Guards config/beyond-acting-choices.yaml: valid on top of beyond.yaml, it only adds two
    acting nets, each differing from ng_acting in one choice (its weights' forgetting, its
    schedules' length)."""
    beyond = load_config([REPO / "config/config.yaml", REPO / "config/beyond.yaml"])
    choices = load_config([REPO / "config/config.yaml", REPO / "config/beyond.yaml",
                           REPO / "config/beyond-acting-choices.yaml"])
    validate_config(choices, SCHEMA, root=REPO)
    added = set(choices["nets"]) - set(beyond["nets"])
    assert {net: s for net, s in choices["nets"].items() if net not in added} == beyond["nets"]
    reference = beyond["nets"]["ng_acting"]
    for net in added:
        differs = {key for key in reference if choices["nets"][net][key] != reference[key]}
        assert len(differs) == 1 and differs <= {"eta_min", "steps"}, (net, differs)
