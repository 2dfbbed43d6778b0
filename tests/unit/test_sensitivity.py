"""The sensitivity run's library: its variants, their checks, what they reuse, and its tables."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from matplotlib.figure import Figure

from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE
from mcng.pipeline import sensitivity as sens
from mcng.pipeline.config import ConfigError, load_config, load_schema, merge
from mcng.pipeline.stages import stage_reads
from mcng.report.figures.sensitivity import figure_sensitivity

REPO = Path(__file__).resolve().parents[2]
SCHEMA = REPO / "workflow/schemas/config.schema.yaml"
NETS = ["ng", "mcng1", "mcng2", "mcng1_smoothed", "mcng2_smoothed"]
SIMULATED = ("train_sensorimotor", "trials", "behaviour_table", "claims")


@pytest.fixture(scope="module")
def config() -> dict:
    return load_config([REPO / "config/config.yaml"])


@pytest.fixture(scope="module")
def schema() -> dict:
    return load_schema(SCHEMA)


def with_axes(config: dict, axes: dict) -> dict:
    return merge(config, {"sensitivity": {"axes": axes}})


def plan(config: dict, overlay: dict) -> dict:
    return sens.reuse_plan(config, merge(config, overlay))


def rerun(plan_: dict) -> set:
    """The (stage, part) pairs a variant runs itself (in full or replaying the default's path)."""
    return {key for key, state in plan_.items() if state is not sens.Reuse.REUSE}


def replayed(plan_: dict) -> set:
    """The (stage, part) pairs a variant runs along the default's recorded path."""
    return {key for key, state in plan_.items() if state is sens.Reuse.REPLAY}


def test_the_config_files_variants_are_valid_and_the_cramped_one_is_cramped_yaml(config):
    run = load_config([REPO / "config/config.yaml", REPO / "config/sensitivity.yaml"])
    sens.validate_sensitivity(run, str(SCHEMA), root=str(REPO))
    found = sens.variants(run)
    assert list(found) == ["depth1", "depth3", "depth8", "turn0.8", "collision-5", "reactive",
                           "cramped"]
    assert found["cramped"].overlay == load_config([REPO / "config/cramped.yaml"])
    assert found["depth3"].axis == "depth" and found["depth3"].setting == "sensorimotor.depth = 3"
    assert "sensitivity" not in found["depth3"].config
    assert found["depth3"].config["sensorimotor"]["depth"] == 3


def test_without_a_sensitivity_section_there_are_no_variants(config, schema):
    assert sens.variants(config) == {}
    assert sens.variants(with_axes(config, {})) == {}
    assert sens.sensitivity_problems(config, schema, str(REPO)) == []


def test_a_depth_variant_runs_only_its_trials_and_what_reads_them(config):
    # The exploration policy's online learning does not read the depth.
    assert rerun(plan(config, {"sensorimotor": {"depth": 3}})) == {
        ("trials", None), ("behaviour_table", None), ("claims", None)}


@pytest.mark.parametrize("overlay", [{"reward": {"turn": 0.8}}, {"reward": {"collision": -5.0}},
                                     {"sensorimotor": {"policy": "reactive"}}],
                         ids=["turn reward", "collision reward", "reactive policy"])
def test_a_reward_or_policy_variant_reuses_the_walks_and_the_gases(config, overlay):
    # The walk records no rewards and a plain gas no control constant: neither is recollected.
    # The planner criterion evaluates its perfect planner's steps under the reward, not the
    # policy (the sensitivity run has no rule for it: the variants vary around the default's).
    criterion = {("planner_criterion", None)} if "reward" in overlay else set()
    assert rerun(plan(config, overlay)) == {("train_sensorimotor", None), ("trials", None),
                                            ("behaviour_table", None), ("claims", None)
                                            } | criterion


@pytest.mark.parametrize("overlay", [{"reward": {"turn": 0.8}}, {"reward": {"collision": -5.0}}],
                         ids=["turn reward", "collision reward"])
def test_a_reward_variant_replays_the_defaults_online_path_under_exploration(config, overlay):
    # The path does not read the reward; what learns along it does, and so does all downstream.
    assert replayed(plan(config, overlay)) == {("train_sensorimotor", None)}


def test_the_reactive_policy_and_another_world_replay_nothing(config):
    # The reactive policy picks by the learned evaluation: its path reads the reward.
    reactive = merge(config, {"sensorimotor": {"policy": "reactive"}})
    assert replayed(plan(reactive, {"reward": {"turn": 0.8}})) == set()
    assert replayed(plan(config, {"sensorimotor": {"policy": "reactive"}})) == set()
    # Another world's walks and gases are its own: nothing upstream of the learning is reused.
    assert replayed(plan(config, {"scenario": "data/scenarios/cramped.yaml",
                                  "reward": {"turn": 0.8}})) == set()
    assert replayed(plan(config, {"scenario": "data/scenarios/cramped.yaml"})) == set()


def test_a_reward_variant_with_one_net_retrained_relearns_the_seeds_nets_in_full(config):
    # A net's replay reads the default's gas of that net: retrained, it has another path; and
    # one job learns every net of a seed, so that job learns them all in the simulator.
    variant = {"reward": {"turn": 0.8}, "nets": {"mcng2": {"lambda_final": 0.1}}}
    assert replayed(plan(config, variant)) == set()
    assert ("train_sensorimotor", None) in rerun(plan(config, variant))


def test_a_reward_variant_with_more_online_steps_reruns(config):
    variant = {"reward": {"turn": 0.8}, "sensorimotor": {"online_steps": 7000}}
    assert replayed(plan(config, variant)) == set()


def test_a_plan_state_is_not_a_boolean(config):
    # Every state is a non-empty string: a caller testing one as a boolean must fail loudly.
    with pytest.raises(TypeError, match=r"Reuse\.REUSE"):
        bool(plan(config, {})[("collect", None)])


def test_under_the_reactive_policy_the_online_learning_reads_the_depth(config):
    reactive = merge(config, {"sensorimotor": {"policy": "reactive"}})
    assert ("train_sensorimotor", None) in rerun(plan(reactive, {"sensorimotor": {"depth": 3}}))


def test_another_world_recollects_everything_but_the_theory_check(config):
    rerun_ = rerun(plan(config, {"scenario": "data/scenarios/cramped.yaml"}))
    every = set(sens.reuse_plan(config, config))
    assert rerun_ == {key for key in every if key[0] != "magnification_cases"}


def test_one_nets_schedule_retrains_the_gases_and_what_follows(config):
    rerun_ = rerun(plan(config, {"nets": {"mcng2": {"lambda_final": 0.1}}}))
    assert rerun_ == {("train_gas", None), ("train_sensorimotor", None), ("trials", None),
                      ("entropy_table", None), ("behaviour_table", None),
                      ("sensory_statistics", None), ("claims", None)}


def test_the_dimension_reruns_the_gases_that_read_it(config):
    rerun_ = rerun(plan(config, {"dimension": {"n_radii": 30}}))
    assert {("dimension", None), ("train_gas", None)} <= rerun_
    # Without a controlled net no gas reads d_GP.
    plain = merge(config, {"nets": {"ng": config["nets"]["ng"]}})
    plain["nets"] = {"ng": config["nets"]["ng"]}
    assert ("train_gas", None) not in rerun(plan(plain, {"dimension": {"n_radii": 30}}))


def test_the_control_bound_retrains_the_gases_but_no_walk(config):
    rerun_ = rerun(plan(config, {"gas": {"eps_max": 0.8}}))
    assert ("train_gas", None) in rerun_
    assert ("collect", None) not in rerun_ and ("dimension", None) not in rerun_


def test_a_variant_equal_to_the_default_reuses_everything(config):
    same = {"sensorimotor": {"depth": config["sensorimotor"]["depth"]}}
    assert rerun(plan(config, same)) == set()


BAD_VARIANTS = [
    ("unknown key", {"turn": {"t": {"reward": {"turnn": 0.8}}}},
     "sensitivity.axes.turn.t.reward.turnn: unknown key"),
    ("bad value", {"depth": {"d0": {"sensorimotor": {"depth": 0}}}},
     "sensitivity.axes.depth.d0.sensorimotor.depth:"),
    ("unknown top-level key", {"x": {"v": {"rewards": {"turn": 0.8}}}},
     "sensitivity.axes.x.v.rewards: unknown key"),
    ("missing scenario", {"world": {"w": {"scenario": "data/scenarios/none.yaml"}}},
     "sensitivity.axes.world.w.scenario: file not found"),
    ("non-finite reward", {"r": {"nan": {"reward": {"collision": float("nan")}}}},
     "sensitivity.axes.r.nan.reward.collision"),
    ("the seeds", {"s": {"more": {"seeds": [0, 1]}}}, "sensitivity.axes.s.more.seeds:"),
    ("a new net", {"n": {"big": {"nets": {"ng100": {"n_units": 100, "steps": 1000,
                                                     "control": "none"}}}}},
     "sensitivity.axes.n.big.nets.ng100: a variant cannot add a net"),
    ("the theory check's schedule", {"g": {"e": {"gas": {"eps0": 0.5}}}},
     "sensitivity.axes.g.e.gas.eps0: the theory check reads it"),
    ("the default's name", {"a": {sens.DEFAULT: {"sensorimotor": {"depth": 3}}}},
     f"sensitivity.axes.a.{sens.DEFAULT}: '{sens.DEFAULT}' names the default's own rows"),
    ("a name twice", {"a": {"v": {"sensorimotor": {"depth": 3}}},
                      "b": {"v": {"sensorimotor": {"depth": 8}}}},
     "sensitivity.axes.b.v: the variant name is also used in axis 'a'"),
]


@pytest.mark.parametrize(("kind", "axes", "message"), BAD_VARIANTS,
                         ids=[kind for kind, _, _ in BAD_VARIANTS])
def test_a_bad_variant_is_refused_naming_its_key(config, schema, kind, axes, message):
    problems = sens.sensitivity_problems(with_axes(config, axes), schema, str(REPO))
    assert any(message in problem for problem in problems), problems
    with pytest.raises(ConfigError, match="invalid configuration"):
        sens.validate_sensitivity(with_axes(config, axes), str(SCHEMA), root=str(REPO))


def test_a_sensitivity_run_does_not_combine_with_a_sweep(config, schema):
    swept = merge(with_axes(config, {"d": {"d3": {"sensorimotor": {"depth": 3}}}}),
                  {"sweep": {"n_units": [10]}})
    assert any(p.startswith("sensitivity: cannot be combined with a neuron sweep")
               for p in sens.sensitivity_problems(swept, schema, str(REPO)))


def test_a_badly_named_variant_fails_the_schema(config, schema):
    from mcng.pipeline.config import schema_problems

    problems = schema_problems(with_axes(config, {"d": {"a/b": {}}}), schema)
    assert problems and problems[0].startswith("sensitivity.axes.d")


def claims_frame(verdicts: dict[str, str]) -> pd.DataFrame:
    rows = [{"source": "behaviour", "id": claim, "claim": f"the claim {claim}",
             "verdict": verdict, "effect": 0.1, "effect_low": 0.0, "effect_high": 0.2,
             "p_value": 0.01} for claim, verdict in verdicts.items()]
    rows.append({"source": "magnification", "id": "theory", "claim": "theory",
                 "verdict": SUPPORTED})
    return pd.DataFrame(rows)


@pytest.fixture
def two_variants() -> tuple[dict, list]:
    run = {"sensitivity": {"axes": {"depth": {"depth3": {"sensorimotor": {"depth": 3}}},
                                    "turn": {"turn0.8": {"reward": {"turn": 0.8}}}}}}
    claims = {sens.DEFAULT: claims_frame({"a": SUPPORTED, "b": UNDECIDABLE}),
              "depth3": claims_frame({"b": NOT_SUPPORTED, "a": SUPPORTED}),
              "turn0.8": claims_frame({"a": UNDECIDABLE, "b": UNDECIDABLE})}
    return claims, list(sens.variants(run).values())


def test_the_table_has_one_row_per_claim_and_variant_in_the_defaults_order(two_variants):
    table = sens.sensitivity_table(*two_variants)
    assert list(zip(table["id"], table["variant"], strict=True)) == [
        ("a", sens.DEFAULT), ("a", "depth3"), ("a", "turn0.8"),
        ("b", sens.DEFAULT), ("b", "depth3"), ("b", "turn0.8")]
    assert "theory" not in set(table["id"])  # the theory check is never varied
    assert table.loc[1, "axis"] == "depth" and table.loc[1, "setting"] == "sensorimotor.depth = 3"
    assert table.loc[0, "effect_low"] == 0.0 and table.loc[0, "p_value"] == 0.01


def test_the_summary_says_robust_or_which_choice_flips_a_claim(two_variants):
    summary = sens.sensitivity_summary(sens.sensitivity_table(*two_variants)).set_index("id")
    assert not summary.loc["a", "robust"] and summary.loc["a", "flipped_by"] == "turn0.8"
    assert summary.loc["a", "summary"] == (
        f"Supported by default, but {UNDECIDABLE} with reward.turn = 0.8 (turn).")
    assert summary.loc["b", "flipping_axes"] == "depth"
    robust = sens.sensitivity_summary(sens.sensitivity_table(
        {**two_variants[0], "depth3": two_variants[0][sens.DEFAULT],
         "turn0.8": two_variants[0][sens.DEFAULT]}, two_variants[1]))
    assert robust["robust"].all()
    assert robust["summary"].iloc[0] == (
        f"Robust: {SUPPORTED} in every variant (2 besides the default).")


def test_a_variant_without_a_claim_is_refused(two_variants):
    claims, found = two_variants
    claims = {**claims, "depth3": claims["depth3"].iloc[1:]}
    with pytest.raises(ValueError, match="variant 'depth3': no verdict on claim 'b'"):
        sens.sensitivity_table(claims, found)


def test_the_figure_is_a_figure_with_a_cell_per_claim_and_variant(two_variants):
    figure = figure_sensitivity(sens.sensitivity_table(*two_variants))
    assert isinstance(figure, Figure)
    ax = figure.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == [sens.DEFAULT, "depth3", "turn0.8"]
    assert ax.images[0].get_array().shape == (2, 3)



# ---------------------------------------------------------------------- the grid

GRID = {"depth": {"sensorimotor.depth": [1, 3, 5]}, "collision": {"reward.collision": [-1.0, -5]}}


def with_grid(config: dict, grid: dict = GRID, axes: dict | None = None) -> dict:
    section: dict = {"grid": grid}
    if axes is not None:
        section["axes"] = axes
    return merge(config, {"sensitivity": section})


def test_the_grid_expands_to_every_combination_named_from_its_values(config):
    """Guards the expansion: the product of the two axes, the first varying slowest, each
    variant's overlay the dotted keys' values, its name generated from them."""
    found = sens.variants(with_grid(config))
    assert list(found) == ["depth1_collision-1", "depth1_collision-5", "depth3_collision-1",
                           "depth3_collision-5", "depth5_collision-1", "depth5_collision-5"]
    variant = found["depth3_collision-5"]
    assert variant.overlay == {"sensorimotor": {"depth": 3}, "reward": {"collision": -5}}
    assert variant.config["sensorimotor"]["depth"] == 3
    assert variant.config["reward"]["collision"] == -5
    assert variant.config["reward"]["turn"] == config["reward"]["turn"]
    assert variant.coordinates == (("depth", 3), ("collision", -5))
    assert variant.where == "sensitivity.grid.depth3_collision-5"
    assert sens.grid_coordinates(with_grid(config))["depth1_collision-1"] == [
        ("sensorimotor.depth", 1), ("reward.collision", -1.0)]


def test_the_config_files_grid_is_valid_and_has_the_24_settings(config, schema):
    run = load_config([REPO / "config/config.yaml", REPO / "config/contrast.yaml"])
    assert sens.sensitivity_problems(run, schema, str(REPO)) == []
    found = sens.variants(run)
    assert len(found) == 24 and sens.axis_variants(run) == []
    assert {v.config["sensorimotor"]["depth"] for v in found.values()} == set(range(1, 13))


def test_the_sensitivity_table_takes_the_axes_variants_only(config):
    both = with_grid(config, axes={"turn": {"turn0.8": {"reward": {"turn": 0.8}}}})
    assert [v.name for v in sens.axis_variants(both)] == ["turn0.8"]
    assert len(sens.variants(both)) == 7


def test_a_grid_variant_named_like_an_axis_variant_is_refused_naming_it(config, schema):
    """Guards the name clash: both would write data/sensitivity/<name>/."""
    clash = with_grid(config, axes={"d": {"depth3_collision-5": {"sensorimotor": {"depth": 8}}}})
    problems = sens.sensitivity_problems(clash, schema, str(REPO))
    assert any(p.startswith("sensitivity.grid.depth3_collision-5: the grid's generated variant "
                            "name is also a variant of sensitivity.axes.d") for p in problems), \
        problems


BAD_GRIDS = [
    ("unknown key", {"d": {"sensorimotor.dept": [1]}, "c": {"reward.collision": [-1.0]}},
     "sensitivity.grid.d1_c-1.sensorimotor.dept: unknown key"),
    ("bad value", {"d": {"sensorimotor.depth": [0, 3]}, "c": {"reward.collision": [-1.0]}},
     "sensitivity.grid.d0_c-1.sensorimotor.depth:"),
    ("the seeds", {"s": {"seeds": [3]}, "c": {"reward.collision": [-1.0]}},
     "sensitivity.grid.s3_c-1.seeds: a variant cannot change it"),
    ("non-integer depth", {"d": {"sensorimotor.depth": [2.5]}, "c": {"reward.collision": [-1]}},
     "sensitivity.grid.d2.5_c-1.sensorimotor.depth: 2.5 is not of type 'integer'"),
]


@pytest.mark.parametrize(("kind", "grid", "message"), BAD_GRIDS,
                         ids=[kind for kind, _, _ in BAD_GRIDS])
def test_a_bad_grid_variant_is_refused_naming_its_key(config, schema, kind, grid, message):
    """Guards that every generated variant's merged config is checked like an axis's."""
    problems = sens.sensitivity_problems(with_grid(config, grid), schema, str(REPO))
    assert any(message in problem for problem in problems), problems


def test_the_grid_shares_a_penaltys_sensorimotor_learning_over_its_depths(config):
    """Guards result_owners: the depths of one collision penalty replay the default's online
    steps once (the first such variant's result), every depth runs its own trials, and the grid
    point at the default's depth and penalty is the default run (the grid's depth 5 made the
    default's here, whatever the configured default)."""
    run = with_grid(merge(config, {"sensorimotor": {"depth": 5}}))
    found = list(sens.variants(run).values())
    owners = sens.result_owners(sens.default_config(run), found)
    learning = {name: owner[("train_sensorimotor", None)] for name, owner in owners.items()}
    assert learning == {"depth1_collision-1": sens.DEFAULT, "depth3_collision-1": sens.DEFAULT,
                        "depth5_collision-1": sens.DEFAULT,
                        "depth1_collision-5": "depth1_collision-5",
                        "depth3_collision-5": "depth1_collision-5",
                        "depth5_collision-5": "depth1_collision-5"}
    trials = {name: owner[("trials", None)] for name, owner in owners.items()}
    assert trials == {name: sens.DEFAULT if name == "depth5_collision-1" else name
                      for name in owners}
    assert all(owner[("train_gas", None)] == sens.DEFAULT for owner in owners.values())


def test_variants_share_no_result_whose_upstream_differs(config):
    """Guards the upstream condition of result_owners: two depths' behaviour tables read the
    same settings, but of different trials, so each variant builds its own."""
    run = with_axes(config, {"a": {"d3": {"sensorimotor": {"depth": 3}}},
                             "b": {"d8": {"sensorimotor": {"depth": 8}}}})
    found = list(sens.variants(run).values())
    assert (stage_reads(found[0].config, "behaviour_table")
            == stage_reads(found[1].config, "behaviour_table"))
    owners = sens.result_owners(sens.default_config(run), found)
    assert owners["d8"][("trials", None)] == "d8"
    assert owners["d8"][("behaviour_table", None)] == "d8"
    assert owners["d8"][("claims", None)] == "d8"
