"""The map of the literal rule's constants: its variants, what they rerun, its tables and its
sentences, the uncapped rule and the report's section."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure
from ng_reference import train_literal_reference

from mcng.experiment import constants as const
from mcng.experiment.magnification import left_the_cube, measure_magnification
from mcng.learning.gas import NeuralGas, draw_indices
from mcng.pipeline import sensitivity as sens
from mcng.pipeline.config import load_config, load_schema, merge
from mcng.report.figures.constants import figure_constants
from mcng.report.sections import shown_sections

REPO = Path(__file__).resolve().parents[2]
SCHEMA = REPO / "workflow/schemas/config.schema.yaml"
SCHEDULE = {"lambda_initial": 5.0, "lambda_final": 0.1, "eps_initial": 0.5, "eps_final": 0.01}


@pytest.fixture(scope="module")
def config() -> dict:
    return load_config([REPO / "config/config.yaml"])


@pytest.fixture(scope="module")
def mapped() -> dict:
    return load_config([REPO / "config/config.yaml", REPO / "config/constants.yaml"])


# ---------------------------------------------------------------------- the variants


def test_the_overlay_is_valid_and_has_every_combination_but_the_default(mapped):
    """Guards the map's expansion: the product of its axes, named from the values (no cap as
    ``none``), less the point at the default's constants, which is the default run."""
    sens.validate_sensitivity(mapped, str(SCHEMA), root=str(REPO))
    found = [v for v in sens.variants(mapped).values() if v.axis == sens.CONSTANTS]
    assert len(found) == 3 * 3 * 2 - 1
    names = [v.name for v in found]
    assert "eps0_0.1_capnone_lf1" in names and "eps0_1_cap0.9_lf0.01" not in names
    uncapped = next(v for v in found if v.name == "eps0_10_capnone_lf0.01")
    assert uncapped.config["gas"]["eps_max"] is None and uncapped.config["gas"]["eps0"] == 10.0
    assert uncapped.where == "sensitivity.constants.eps0_10_capnone_lf0.01"


def test_a_constants_variant_trains_only_the_literal_nets_and_their_plain_net(mapped):
    """Guards the cheapness of the map: a variant's gas job trains mcng1, mcng2 and ng, not the
    smoothed nets nor the perfect map."""
    for variant in sens.variants(mapped).values():
        assert list(variant.config["nets"]) == ["ng", "mcng1", "mcng2"]


def test_a_constants_variant_reuses_the_walks_and_retrains_the_gases(mapped):
    """Guards what a variant reruns: the walk and d_GP are the default's; its gases, tables
    and theory check (literal rule) are its own."""
    variants = list(sens.variants(mapped).values())
    owners = sens.result_owners(sens.default_config(mapped), variants)
    mine = owners["eps0_10_cap0.5_lf0.01"]
    assert mine[("collect", None)] == mine[("dimension", None)] == sens.DEFAULT
    for stage in ("train_gas", "entropy_table", "sensory_statistics"):
        assert mine[(stage, None)] == "eps0_10_cap0.5_lf0.01"
    assert mine[("magnification_cases", "literal")] == "eps0_10_cap0.5_lf0.01"


def test_two_variants_differing_only_in_lambda_final_share_their_theory_check(mapped):
    """Guards the sharing of the theory check: its cases take λ_f from the job, not from the gas
    section, so the λ_f = 1 point runs under its λ_f = 0.01 sibling's name, and the default's
    constants at λ_f = 1 read the default's own."""
    variants = list(sens.variants(mapped).values())
    owners = sens.result_owners(sens.default_config(mapped), variants)
    assert owners["eps0_10_cap0.5_lf1"][("magnification_cases", "literal")] == \
        "eps0_10_cap0.5_lf0.01"
    assert owners["eps0_1_cap0.9_lf1"][("magnification_cases", "literal")] == sens.DEFAULT
    assert owners["eps0_10_cap0.5_lf1"][("train_gas", None)] == "eps0_10_cap0.5_lf1"


def test_a_constants_variant_may_change_what_the_theory_check_reads(config):
    """Guards the exemption: an axis variant of gas.eps0 is refused (the theory check reads it),
    the same value in the constants map is not."""
    schema = load_schema(SCHEMA)
    axis = merge(config, {"sensitivity": {"axes": {"e": {"e10": {"gas": {"eps0": 10.0}}}}}})
    assert any("gas.eps0: the theory check reads it" in p
               for p in sens.sensitivity_problems(axis, schema, str(REPO)))
    mapped = merge(config, {"sensitivity": {"constants": {"e": {"gas.eps0": [10.0]}}}})
    assert sens.sensitivity_problems(mapped, schema, str(REPO)) == []


def test_a_bad_constants_value_is_refused_naming_its_variant(config):
    """Guards the check of each point's merged config: a cap above 1 is named by its variant."""
    mapped = merge(config, {"sensitivity": {"constants": {"cap": {"gas.eps_max": [1.5]}}}})
    problems = sens.sensitivity_problems(mapped, load_schema(SCHEMA), str(REPO))
    assert problems and all(p.startswith("sensitivity.constants.cap1.5.gas.eps_max")
                            for p in problems)


def test_the_report_shows_the_map_only_with_it_and_says_how_otherwise(config, mapped):
    """Guards the conditional section and its fallback note."""
    def shown(run: dict) -> list[str]:
        return [s.title for s in shown_sections(run)
                if s.title.startswith("The constants of eq. 4.9")]

    assert shown(config) == shown(mapped) == ["The constants of eq. 4.9, mapped"]
    with_map = next(s for s in shown_sections(mapped) if s.title.startswith("The constants"))
    without = next(s for s in shown_sections(config) if s.title.startswith("The constants"))
    assert any(getattr(item, "name", "") == "constants_summary" for item in with_map.items)
    assert "config/constants.yaml" in without.items[0].html
    assert not any(getattr(item, "name", "") == "constants_summary" for item in without.items)


# ---------------------------------------------------------------------- no cap


def test_without_a_cap_the_literal_rule_is_eq_4_9_as_written():
    """Guards eps_max = None: the prototypes follow the reference with an infinite cap, no step
    counts as capped, and some rates exceed 1 (so a cap at 1 would have differed)."""
    rng = np.random.default_rng(8)
    X = np.vstack([rng.random((2000, 2)), 0.2 + 0.1 * rng.random((2000, 2))])
    n_units, steps, seed = 8, 300, 3
    gas = NeuralGas(n_units=n_units, steps=steps, control="literal", m=0.5, d_eff=2.0,
                    eps_max=None, random_state=seed, **SCHEDULE).fit(X)
    init_idx, sample_idx = draw_indices(len(X), n_units, steps, seed)
    W, rates, _ = train_literal_reference(X, init_idx, sample_idx, m=0.5, d_eff=2.0,
                                          eps_max=math.inf, **SCHEDULE)
    assert np.isfinite(W).all()
    np.testing.assert_allclose(gas.prototypes_, W, rtol=0, atol=1e-9)
    assert gas.capped_fraction_ == 0.0
    assert rates.max() > 1.0


def test_a_prototype_outside_the_unit_cube_has_left_the_data():
    """Guards the divergence test on small known cases: on the faces is inside."""
    assert not left_the_cube(np.array([[0.0], [0.5], [1.0]]))
    assert left_the_cube(np.array([[0.5], [1.0 + 1e-9]]))
    assert left_the_cube(np.array([[0.5, -1e-9]]))
    assert left_the_cube(np.array([[np.nan, 0.5]]))


def test_the_uncapped_rule_diverges_and_has_no_exponent():
    """Guards the theory check without a cap: its replicates diverge (rates far above 1 carry
    the prototypes off the ramp), are counted, and leave α' undefined, not a number fitted to
    prototypes outside the data."""
    result = measure_magnification(1, 2.0, control="literal", n_units=30, steps=20_000,
                                   random_state=(0, 1), lambda_final=0.01, eps_max=None)
    assert result.diverged == 2 and math.isnan(result.alpha_measured)
    capped = measure_magnification(1, 2.0, control="literal", n_units=30, steps=20_000,
                                   random_state=(0, 1), lambda_final=0.01, eps_max=0.9)
    assert capped.diverged == 0 and math.isfinite(capped.alpha_measured)


# ---------------------------------------------------------------------- the tables


POINTS = {"default": {"eps0": 1.0, "eps_max": 0.9, "lambda_final": 0.01},
          "eps0_10_capnone_lf0.01": {"eps0": 10.0, "eps_max": None, "lambda_final": 0.01}}


def _cases(alpha_m2: float, lambda_final: float = 0.01, diverged: int = 0) -> pd.DataFrame:
    return pd.DataFrame({
        "dim": [1, 1, 1], "control": ["literal"] * 3, "m": [0.0, 2.0, 2.0],
        "lambda_final": [lambda_final, lambda_final, 1.0], "alpha_theory": [1 / 3, 1.0, 1.0],
        "alpha_measured": [0.3, alpha_m2, 0.5], "alpha_std": [0.01, 0.02, 0.03],
        "entropy": [3.3, 3.35, 3.2], "entropy_max": [np.log(30)] * 3,
        "capped_fraction": [0.0, 0.3, 0.2], "replicates": [3, 3, 3],
        "diverged": [0, diverged, 0]})


def test_the_theory_table_keeps_the_controlled_cases_at_the_points_lambda_final():
    """Guards the selection (m ≠ 0, the point's λ_f) and the judgement (±THEORY_TOLERANCE)."""
    theory = const.constants_theory(POINTS, {"default": _cases(0.95),
                                             "eps0_10_capnone_lf0.01": _cases(0.7)})
    assert list(theory["point"]) == list(POINTS)
    assert (theory["m"] == 2.0).all() and (theory["lambda_final"] == 0.01).all()
    assert list(theory["meets_theory"]) == [True, False]
    assert list(theory["cap"]) == ["0.9", "none"] and math.isnan(theory["eps_max"].iloc[1])
    assert theory["alpha_error"].iloc[1] == pytest.approx(-0.3)


def _entropy(low: float, high: float, paper: float = 3.373) -> pd.DataFrame:
    return pd.DataFrame({
        "net_controlled": ["mcng1", "mcng1_smoothed"], "control": ["literal", "smoothed"],
        "compared_with": ["ng", "ng"], "steps": [117210, 117210], "n_seeds": [10, 10],
        "entropy_controlled_mean": [(low + high) / 2, 3.36],
        "entropy_controlled_sd": [0.01, 0.01], "entropy_controlled_min": [low, 3.35],
        "entropy_controlled_max": [high, 3.37], "h_max": [np.log(30)] * 2,
        "paper_entropy_controlled": [paper, np.nan], "entropy_ng_mean": [3.12, 3.12],
        "capped_fraction_mean": [0.07, 0.005]})


REPRESENTATION = pd.DataFrame({"net": ["ng", "mcng1"], "unit_share_near": [0.48, 0.29],
                               "data_share_near": [0.25, 0.25],
                               "median_unit_clearance": [0.05, 0.09]})


def test_the_robot_table_has_the_literal_nets_and_whether_the_paper_is_in_range():
    """Guards the robot table: literal nets only, the paper's value against the seeds' range,
    and the plain net's share of near units beside the net's."""
    # The paper's value between the lowest seed and the mean is within the range.
    robot = const.constants_robot(
        POINTS, {"default": _entropy(3.35, 3.38, paper=3.355),
                 "eps0_10_capnone_lf0.01": _entropy(3.0, 3.2, paper=3.355)},
        {point: REPRESENTATION for point in POINTS})
    assert list(robot["net"]) == ["mcng1", "mcng1"]
    assert list(robot["paper_in_range"]) == [True, False]
    assert robot["plain_unit_share_near"].iloc[0] == 0.48
    assert robot["unit_share_near"].iloc[0] == 0.29


def test_the_trace_is_the_mean_over_seeds_per_step():
    """Guards the trace: per point, net and step the mean and sd over the seeds' traces."""
    values = [(3.0, 3.3), (3.1, 3.5), (3.5, 3.6)]
    records = [{"net": "mcng2", "seed": seed, "entropy_trace": np.array([[10, a], [20, b]])}
               for seed, (a, b) in enumerate(values)]
    trace = const.constants_trace({"default": POINTS["default"]}, {"default": records})
    assert list(trace["step"]) == [10, 20]
    assert trace["entropy"].tolist() == pytest.approx(np.mean(values, axis=0))
    assert trace["entropy_sd"].iloc[0] == pytest.approx(np.std([3.0, 3.1, 3.5], ddof=1))
    assert (trace["n_seeds"] == 3).all()


# ---------------------------------------------------------------------- the sentences


def test_the_theory_sentence_names_the_settings_that_meet_it_or_the_closest_miss():
    """Guards the first answer: the meeting setting named, or else the closest miss, and the
    diverged replicates of the uncapped rule counted."""
    met = const.constants_theory(POINTS, {"default": _cases(0.95),
                                          "eps0_10_capnone_lf0.01": _cases(0.7, diverged=1)})
    text = " ".join(const.theory_sentences(met))
    assert "within ±0.1 at 1 of 2 settings: eps0 = 1, eps_max = 0.9" in text
    assert "1 of 3 replicates" in text
    missed = const.constants_theory(POINTS, {"default": _cases(0.6),
                                             "eps0_10_capnone_lf0.01": _cases(0.8)})
    text = " ".join(const.theory_sentences(missed))
    assert "no setting of the 2 meets it" in text
    assert "the closest is 0.800 ± 0.020 at eps0 = 10, eps_max = none" in text


def test_the_table1_sentence_counts_the_settings_within_the_seeds_range():
    robot = const.constants_robot(
        POINTS, {"default": _entropy(3.35, 3.38), "eps0_10_capnone_lf0.01": _entropy(3.0, 3.2)},
        {point: REPRESENTATION for point in POINTS})
    text = " ".join(const.table1_sentences(robot, "default"))
    assert "(within the seeds' range)" in text
    assert "at 1 of 2 settings: eps0 = 1, eps_max = 0.9, λ_f = 0.01" in text
    assert "runs from 3.100 to 3.365" in text


def _map_tables() -> tuple[pd.DataFrame, pd.DataFrame]:
    """The theory and robot tables of the two points: the default's α' 0.95, the other's 0.7,
    the same entropies at both."""
    theory = const.constants_theory(POINTS, {"default": _cases(0.95),
                                             "eps0_10_capnone_lf0.01": _cases(0.7)})
    robot = const.constants_robot(
        POINTS, {point: _entropy(3.35, 3.38) for point in POINTS},
        {point: REPRESENTATION for point in POINTS})
    return theory, robot


def test_the_cap_sentence_gives_each_caps_capped_share_and_error():
    theory, robot = _map_tables()
    sentences = const.cap_sentences(theory, robot)
    assert sentences[0].startswith("eps_max = 0.9: 30.0 % of the known densities' steps")
    assert "mean |α' − α(m+1)| 0.050" in sentences[0]
    assert sentences[1].startswith("eps_max = none")


def test_the_trace_sentence_counts_the_settings_still_moving_at_the_end():
    """Guards the fourth answer: a trace that rises over its last quarter by more than the
    seeds' sd counts as still moving, a flat one does not."""
    rows = []
    for point, end in (("default", 3.30), ("eps0_10_capnone_lf0.01", 3.40)):
        rows += [{"point": point, "eps0": POINTS[point]["eps0"], "cap": "x",
                  "lambda_final": 0.01, "net": "mcng2", "step": step, "entropy": value}
                 for step, value in ((100, 3.0), (700, 3.30), (1000, end))]
    # The second point rises by 0.1, twice its seeds' sd; the first not at all.
    robot = pd.DataFrame({"point": list(POINTS), "net": ["mcng2"] * 2,
                          "entropy_sd": [0.05, 0.05]})
    text = " ".join(const.trace_sentences(pd.DataFrame(rows), robot))
    assert "at 1 of 2 settings (the largest change +0.1000 at eps0 = 10" in text
    assert "at the default's constants by +0.0000 (seeds' sd 0.0500)" in text


def test_the_summary_has_the_four_questions_and_the_figure_draws():
    theory, robot = _map_tables()
    records = {point: [{"net": "mcng1", "seed": 0, "entropy_trace": np.array([[1, 3.0],
                                                                             [2, 3.1]])}]
               for point in POINTS}
    summary = const.constants_summary(theory, robot, const.constants_trace(POINTS, records))
    assert len(summary) == 4 and summary["answer"].str.len().min() > 20
    assert isinstance(figure_constants(theory, robot), Figure)


def test_the_table1_sentence_says_so_where_the_paper_has_no_value():
    """Guards the small configs' answer: no Table 1 value at their steps is said, not left
    blank."""
    robot = const.constants_robot(
        POINTS, {point: _entropy(3.35, 3.38, paper=np.nan) for point in POINTS},
        {point: REPRESENTATION for point in POINTS})
    text = " ".join(const.table1_sentences(robot, "default"))
    assert text.startswith("mcng1: the paper's Table 1 has no value at 117210 steps")


def test_a_literal_net_may_have_its_own_cap_or_none_a_plain_net_not(config):
    """Guards the per-net check of a key two rules share: eps_max (null too) on a literal net
    is accepted, on a plain net refused naming both rules."""
    from mcng.pipeline.config import config_problems

    schema = load_schema(SCHEMA)
    for cap in (0.5, None):
        literal = merge(config, {"nets": {"mcng1": {"eps_max": cap}}})
        assert config_problems(literal, schema, str(REPO)) == []
    plain = merge(config, {"nets": {"ng": {"eps_max": 0.5}}})
    assert config_problems(plain, schema, str(REPO)) == [
        "nets.ng.eps_max: only literal or smoothed or utility or acting nets use it (this net "
        "has control: none)"]
