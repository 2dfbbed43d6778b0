"""The report: the section list, and the page rendered from it."""

import importlib
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE, verdict_frame
from mcng.pipeline.config import load_config
from mcng.report.page import TEMPLATE_DIR, VIEWS, ReportInputs, caption_text, render_report
from mcng.report.sections import (
    SECTIONS,
    Figure,
    Section,
    Table,
    Text,
    View,
    page_values,
    report_inputs,
    shown_items,
    table_figures,
)

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def config():
    return load_config([REPO / "config/config.yaml"])


def entropy_frame(above):
    return pd.DataFrame([{
        "n_units": 30, "steps": 117210, "net_ng": "ng", "entropy_ng_mean": 3.2,
        "entropy_ng_sd": 0.01, "net_controlled": "mcng1", "control": "literal",
        "lambda_final": 0.01, "capped_fraction_mean": 0.002, "m_mean": 0.47,
        "entropy_controlled_mean": 3.3, "entropy_controlled_sd": 0.02, "h_max": np.log(30),
        "paper_entropy_ng": 3.15502, "paper_entropy_controlled": 3.373282, "n_seeds": 5,
        "compared_with": "ng", "seeds_controlled_above": above}])


def page(config, tmp_path, *items, tables=None):
    """The page of one section holding ``items``, with ``tables`` written as its CSV files."""
    for name, frame in (tables or {}).items():
        path = tmp_path / Table(name).path
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(frame, str):
            path.write_text(frame)
        else:
            frame.to_csv(path, index=False)
    inputs = ReportInputs(config=config, root=tmp_path)
    return render_report(inputs, sections=[Section("A section", tuple(items))])


def test_a_table_keeps_the_file_strings(config, tmp_path):
    html = page(config, tmp_path, Table("t"), tables={"t": "a,b\n0.333333,x<y\n,2\n"})
    assert '<table data-source="t.csv"><caption>reports/tables/t.csv</caption>' in html
    assert "<td>0.333333</td>" in html and 'class="text">x&lt;y</td>' in html
    assert "<td></td>" in html and "<h2>A section</h2>" in html


def test_table1_puts_ours_beside_the_papers(config, tmp_path):
    html = page(config, tmp_path, View("table1", ("entropy",)),
                tables={"entropy": entropy_frame(5)})
    assert "<td>3.2000 ± 0.0100</td><td>3.1550</td>" in html and "3.3733" in html
    assert "<td>5 / 5</td>" in html


def test_the_summary_renders_the_stages_verdicts_without_deciding(config, tmp_path):
    claims = verdict_frame("behaviour", [
        {"id": "a", "claim": "NG passes from the left", "status": "implied",
         "verdict": NOT_SUPPORTED, "unit": "seed", "unit_count": 10, "observed": "0.9",
         "test": "sign-flip"},
        {"id": "b", "claim": "", "verdict": SUPPORTED, "unit": "replicate", "unit_count": 3},
        {"id": "c", "claim": "x", "verdict": "a word no stage writes", "unit": "seed",
         "unit_count": 2}])
    html = page(config, tmp_path, View("claims_summary", ("claims",)),
                tables={"claims": claims})
    assert "NG passes from the left [implied]" in html and "0.9; 10 seeds; sign-flip" in html
    assert '<span class="verdict not-supported">not supported</span>' in html
    assert '<span class="verdict supported">supported</span>' in html
    # Shown as written, in the neutral colour: the page judges nothing.
    assert '<span class="verdict undecided">a word no stage writes</span>' in html


def test_the_summary_gives_both_p_values_and_the_power_of_an_open_claim(config, tmp_path):
    """Guards the summary's numbers: the raw p-value, the adjusted one the verdict rests on
    with its family, and for an open claim what its seeds detect and what it would need."""
    claims = verdict_frame("behaviour", [
        {"id": "a", "claim": "decided", "verdict": SUPPORTED, "unit": "seed", "unit_count": 10,
         "p_value": 0.001, "family": "behaviour", "p_adjusted": 0.02},
        {"id": "b", "claim": "open", "verdict": UNDECIDABLE, "unit": "seed", "unit_count": 10,
         "p_value": 0.0039, "family": "behaviour", "p_adjusted": 0.066,
         "detectable_effect": 0.3673, "seeds_needed": 13.0},
        {"id": "c", "claim": "alone", "verdict": UNDECIDABLE, "unit": "seed", "unit_count": 10,
         "p_value": 0.2, "seeds_needed": math.inf}])
    html = page(config, tmp_path, View("claims_summary", ("claims",)),
                tables={"claims": claims})
    assert "p = 0.001, Holm-adjusted over the behaviour claims 0.02" in html
    assert ("p = 0.0039, Holm-adjusted over the behaviour claims 0.066; the seeds detect an "
            "effect of 0.367 at 80 % power, the observed effect needs 13 seeds") in html
    # A claim judged alone shows one p-value; no finite number of seeds is said as such.
    assert "p = 0.2; the observed effect needs more seeds than can be run" in html
    assert "Holm-adjusted over the  claims" not in html


def test_the_detail_shows_every_claim_with_its_non_empty_columns_as_written(config, tmp_path):
    claims = ("source,id,section,status,claim,paper,test,unit,unit_count,group,reference,"
              "observed,effect,effect_low,effect_high,p_value,family,p_adjusted,verdict,"
              "detectable_effect,seeds_needed\n"
              "behaviour,ng_left,5.2,implied,NG passes from the left,pass,sign-flip,seed,10,"
              "ng,,0.9 of seeds,0.250000,0.1,0.4,0.0625,behaviour,0.5,not supported,,\n"
              "behaviour,open,5.2,stated,A claim left open,,sign-flip,seed,10,ng,,,0.1,-0.1,"
              "0.3,0.2,behaviour,1.0,not decidable at this sample size,0.31234,41.0\n"
              "magnification,alpha_1d,3,stated,,,,replicate,3,,,0.354,,,,,,,supported,,\n")
    html = page(config, tmp_path, View("claims_detail", ("claims",)),
                tables={"claims": claims})
    first, open_claim, second = (part.split("</article>")[0]
                                 for part in html.split('<article class="claim-detail"')[1:4])
    assert ('<span class="verdict not-supported">not supported</span> <code>ng_left</code>'
            " · behaviour · 5.2 · implied") in first
    assert '<p class="claim-text">NG passes from the left</p>' in first
    # The file's strings, not re-formatted: 0.250000 stays, the interval beside it.
    assert "<dt>effect [interval]</dt><dd>0.250000 [0.1, 0.4]</dd>" in first
    assert "<dt>unit</dt><dd>10 seeds</dd>" in first and "<dt>compared</dt><dd>ng</dd>" in first
    # Both p-values, the adjusted one with its family; the power only for an open claim.
    assert "<dt>p-value, one-sided</dt><dd>0.0625</dd>" in first
    assert ("<dt>p-value, Holm-adjusted over the behaviour claims</dt><dd>0.5</dd>"
            in first)
    assert "power" not in first
    assert "<dt>effect detectable at 80 % power</dt><dd>0.312</dd>" in open_claim
    assert "<dt>seeds the observed effect needs</dt><dd>41</dd>" in open_claim
    # No claim text: the id stands in; empty columns are left out.
    assert '<p class="claim-text">alpha_1d</p>' in second
    assert "<dt>test</dt>" not in second and "effect" not in second
    assert "<dt>unit</dt><dd>3 replicates</dd>" in second
    # ... and the whole file, folded below.
    assert '<details><summary>Every column of <code>reports/tables/claims.csv</code>' in html
    assert '<table data-source="claims.csv">' in html


def test_a_paragraph_and_a_caption_are_formatted_from_the_config(config, tmp_path):
    changed = {**config, "seeds": [7, 8, 9],
               "nets": {name: {**net, "n_units": 20} for name, net in config["nets"].items()},
               "camera": {**config["camera"],
                          "receptive_fields": config["camera"]["receptive_fields"][:6]}}
    values = page_values(changed)
    captions = {item.file: caption_text(item.caption, values)
                for section in SECTIONS for item in shown_items(section)
                if isinstance(item, Figure)}
    assert "the 20 prototypes of each net (seed 7)" in captions["prototypes.png"]
    assert "the 6 receptive fields" in captions["camera_pipeline.png"]
    html = page(changed, tmp_path, Text("<p>{{ n_seeds }} seeds, the first {{ seed }}</p>"))
    assert "<p>3 seeds, the first 7</p>" in html


def test_no_text_of_the_section_list_states_a_number_the_config_sets():
    texts = [getattr(item, attr) for section in SECTIONS for item in shown_items(section)
             for attr in ("caption", "html") if hasattr(item, attr)]
    for phrase in ("30 prototypes", "8 receptive fields", "seed 0", "10 seeds"):
        assert not any(phrase in text for text in texts), phrase


def test_the_rule_inputs_are_every_file_the_page_embeds(config):
    files = report_inputs(config)
    assert "reports/tables/claims.csv" in files["tables"]
    assert "reports/figures/seed0/correlation_sum.png" in files["figures"]
    assert "reports/figures/behaviour_stats.png" in files["figures"]
    # A perfect map has no prototypes to animate beside its trials.
    assert files["animations"] == [f"reports/figures/trial_{net}.gif" for net in config["nets"]
                                   if net != "perfect"]
    assert "reports/tables/sweep.csv" not in files["tables"]  # only with a sweep
    sweep = report_inputs({**config, "sweep": {"n_units": [10, 30]}})
    assert "reports/tables/sweep.csv" in sweep["tables"]
    assert "reports/figures/sweep.png" in sweep["figures"]
    # The sensitivity section only with variants (an empty section has none).
    assert report_inputs({**config, "sensitivity": {"axes": {"depth": {}}}}) == files
    sensitivity = report_inputs(
        {**config, "sensitivity": {"axes": {"depth": {"depth3": {"sensorimotor": {"depth": 3}}}}}})
    assert "reports/tables/sensitivity_summary.csv" in sensitivity["tables"]
    assert "reports/figures/sensitivity.png" in sensitivity["figures"]
    assert "reports/tables/contrast.csv" not in sensitivity["tables"]  # only with a grid
    # The contrast section only with a grid, and the sensitivity section not for a grid alone.
    contrast = report_inputs({**config, "sensitivity": {"grid": {
        "depth": {"sensorimotor.depth": [1, 3]}, "collision": {"reward.collision": [-1]}}}})
    assert {"reports/tables/contrast.csv", "reports/tables/contrast_summary.csv"} <= set(
        contrast["tables"])
    assert "reports/figures/contrast.png" in contrast["figures"]
    assert "reports/tables/sensitivity.csv" not in contrast["tables"]


def test_every_view_has_a_template_and_every_drawn_figure_a_function():
    views = {item.name for section in SECTIONS for item in shown_items(section)
             if isinstance(item, View)}
    assert views == set(VIEWS)
    assert all((TEMPLATE_DIR / "views" / f"{name}.html.j2").is_file() for name in views)
    drawn = table_figures()
    assert set(drawn) == {"magnification", "behaviour_stats", "sweep", "sensitivity",
                           "contrast", "constants", "learning_curves"}
    for figure in drawn.values():
        module, _, function = figure.draw.partition(":")
        assert module.startswith("mcng.report.figures.")
        assert callable(getattr(importlib.import_module(module), function))


def test_the_behaviour_in_words_lists_claims_by_verdict_and_places_the_perfect_map():
    """Guards the behaviour section's sentences: only behavioural claims, grouped by their
    verdict in the table's order; the perfect map's rate per start placed against the range
    of the nets' (above, below, within), the control itself not counted among the nets."""
    from mcng.report.page import behaviour_in_words

    claims = pd.DataFrame({"source": ["behaviour", "entropy", "behaviour", "behaviour"],
                           "id": ["a", "e", "b", "c"],
                           "verdict": ["not supported", "supported", "supported", "not supported"]})
    behaviour = pd.DataFrame({
        "net": ["ng", "mcng1", "perfect"] * 3,
        "side": ["left"] * 3 + ["right"] * 3 + ["safe"] * 3,
        "collision_rate": [0.4, 0.5, 0.6, 0.3, 0.1, 0.05, 0.2, 0.6, 0.4]})
    words = behaviour_in_words(claims, behaviour, ["perfect"])
    assert words["n_claims"] == 3
    assert list(words["by_verdict"].items()) == [("supported", ["b"]),
                                                 ("not supported", ["a", "c"])]
    assert [(c["side"], c["rate"], c["place"], c["nets"]) for c in words["comparisons"]] == [
        ("left", "0.600", "above every net's", "0.400–0.500"),
        ("right", "0.050", "below every net's", "0.100–0.300"),
        ("safe", "0.400", "within the nets'", "0.200–0.600")]
    assert behaviour_in_words(claims, behaviour, [])["comparisons"] == []


def test_beyond_the_paper_is_shown_with_a_utility_net_and_says_the_tables_numbers(config,
                                                                                 tmp_path):
    """Guards the section "Beyond the paper": absent from the paper's run, present with
    config/beyond.yaml, and its sentences are the representation and behaviour tables' numbers
    (fails if the view hard-codes or drops them, or the section is shown in the default run)."""
    from mcng.report.sections import shown_sections

    beyond = load_config([REPO / "config/config.yaml", REPO / "config/beyond.yaml"])
    # The utility net's part alone (the acting nets' part has a test of its own).
    beyond["nets"] = {net: settings for net, settings in beyond["nets"].items()
                      if settings.get("learning") != "acting"}
    assert "Beyond the paper" not in [s.title for s in shown_sections(config)]
    (section,) = [s for s in shown_sections(beyond) if s.title == "Beyond the paper"]
    representation = pd.DataFrame([
        {"net": "ng", "seeds": 10, "units_near": 71, "units": 300, "unit_share_near": 0.2367,
         "data_share_near": 0.1234, "median_unit_clearance": 0.081, "qe_near": 0.31,
         "qe_free": 0.21, "reference": "", "effect": np.nan, "effect_low": np.nan,
         "effect_high": np.nan, "p_adjusted": np.nan, "verdict": ""},
        {"net": "utility", "seeds": 10, "units_near": 97, "units": 300,
         "unit_share_near": 0.3233, "data_share_near": 0.1234, "median_unit_clearance": 0.052,
         "qe_near": 0.27, "qe_free": 0.23, "reference": "ng", "effect": 0.0867,
         "effect_low": 0.015, "effect_high": 0.157, "p_adjusted": 0.0091,
         "verdict": SUPPORTED}])
    behaviour = pd.DataFrame([
        {"net": net, "side": "left", "collision_rate": rate, "collision_low": rate - 0.1,
         "collision_high": rate + 0.1} for net, rate in (("ng", 0.45), ("utility", 0.25))])
    # The claims stage's verdict and p-value, which the page shows (Holm over the family).
    claims = verdict_frame("representation", [
        {"id": "representation_utility_more_near_units_than_ng", "p_value": 0.0091,
         "p_adjusted": 0.0182, "verdict": UNDECIDABLE}])
    html = " ".join(page(beyond, tmp_path, *section.items, tables={
        "representation": representation, "behaviour": behaviour, "claims": claims}).split())
    assert "97 of its 300 units (0.323)" in html and "ng 71 of 300 (0.237)" in html
    assert "0.087 (95 % interval 0.015 to 0.157" in html and "p = 0.0182" in html
    assert f"<strong>{UNDECIDABLE}</strong>" in html
    assert "left start 0.250 (0.150 to 0.350) against ng's 0.450" in html



def test_the_learning_curves_are_shown_with_acting_nets_and_say_the_tables_numbers(config,
                                                                                  tmp_path):
    """Guards the part "Learning while acting" of "Beyond the paper": shown when the config has
    acting nets (without the utility net's part, whose tables that run need not have), absent
    otherwise, its figure and tables among the report's inputs, and its sentences the tables'
    numbers: both nets' median steps to reach, the claims stage's verdict, the cost at the
    full life (fails if the view hard-codes or drops them, or the part is shown without acting
    nets)."""
    from test_learning_curves import CLOSED, curves

    from mcng.experiment import learning_curves as lc
    from mcng.report.sections import shown_sections

    acting = {**config, "nets": {**config["nets"], "ng_acting": {
        "n_units": 30, "control": "none", "learning": "acting", "closed": "ng"}}}
    assert "reports/figures/learning_curves.png" not in report_inputs(config)["figures"]
    files = report_inputs(acting)
    assert "reports/figures/learning_curves.png" in files["figures"]
    assert {"reports/tables/learning_curves.csv", "reports/tables/learning_steps.csv"} <= set(
        files["tables"])
    (section,) = [s for s in shown_sections(acting) if s.title == "Beyond the paper"]
    per_seed = curves([CLOSED] * 4, [(6,) * 6, (6,) * 6, (18,) * 6, (6,) * 6])
    closed = {"ng_acting": "ng"}
    steps = lc.steps_to_reach_table(per_seed, closed)
    claims = verdict_frame("learning_curves", lc.steps_verdicts(steps))
    items = [item for item in shown_items(section, acting) if not isinstance(item, Figure)]
    html = " ".join(page(acting, tmp_path, *items, tables={
        "learning_curves": lc.learning_curves_table(per_seed, closed, 19535),
        "learning_steps": steps, "claims": claims}).split())
    assert "<h3>Learning while acting</h3>" in html
    assert "Clustering by utility" not in html
    assert ("after a median of 1 000 environment steps (never, in 1 of 4 seeds: counted as "
            "twice the last checkpoint); ng needed a median of 8 000") in html
    assert f"<strong>{claims.loc[0, 'verdict']}</strong>" in html
    assert f"p = {claims.loc[0, 'p_adjusted']:.3f} over the claims beyond the paper" in html
    # At 25 535 steps: ng 4 of 20, ng_acting 6 (three seeds) and 18 (one) of 20.
    assert "ng_acting collides in 0.450 of its trials against 0.200" in html
    assert "its winner entropy is 2.755 nats against 3.255" in html
    assert "it collided 262.0 times while living those steps against 255.0" in html
