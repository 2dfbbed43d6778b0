"""The table checks catch what they claim to catch."""

import numpy as np
import pandas as pd
import yaml

from mcng.report.checks import invariant_problems, result_checks, table_problems


def write(tmp_path, frame, name="entropy_by_seed"):
    frame.to_csv(tmp_path / f"{name}.csv", index=False)


def schema_file(tmp_path):
    schema = {"tables": {"entropy_by_seed": {"columns": {
        "seed": "int", "net": "str", "n_units": "int", "paper_rule": "bool",
        "entropy": "float", "h_max": "float", "d_gp": "float?"}}}}
    path = tmp_path / "schema.yaml"
    path.write_text(yaml.safe_dump(schema))
    return path


def good_frame():
    return pd.DataFrame({"seed": [0, 1], "net": ["ng", "mc"], "n_units": [30, 30],
                         "paper_rule": [False, True], "entropy": [3.0, 3.3],
                         "h_max": [np.log(30)] * 2, "d_gp": [np.nan, 4.2]})


def test_good_table_passes(tmp_path):
    write(tmp_path, good_frame())
    assert table_problems(tmp_path, schema_file(tmp_path)) == []


def test_structural_problems_are_found(tmp_path):
    frame = good_frame().drop(columns="h_max").assign(extra=1)
    frame["seed"] = [0.5, 1.0]
    frame["paper_rule"] = ["no", "yes"]
    write(tmp_path, frame)
    problems = "\n".join(table_problems(tmp_path, schema_file(tmp_path)))
    assert "missing columns ['h_max']" in problems
    assert "undeclared columns ['extra']" in problems
    assert "entropy_by_seed.seed: not int" in problems
    assert "entropy_by_seed.paper_rule: not bool" in problems


def test_missing_table_and_empty_values(tmp_path):
    frame = good_frame()
    frame.loc[1, "net"] = None
    write(tmp_path, frame)
    assert any("net: 1 empty" in p for p in table_problems(tmp_path, schema_file(tmp_path)))
    (tmp_path / "entropy_by_seed.csv").unlink()
    assert table_problems(tmp_path, schema_file(tmp_path)) == ["entropy_by_seed: table missing"]


def test_invariants():
    frame = good_frame()
    frame.loc[1, "entropy"] = 3.5  # above ln 30
    assert any("outside [0, ln N]" in p for p in invariant_problems({"entropy_by_seed": frame}))
    behaviour = pd.DataFrame({"collision_rate": [0.5, 1.2], "collision_low": [0.2, 0.9],
                              "collision_high": [0.4, 1.0], "goal_rate": [0.1, 0.0],
                              "goal_low": [0.0, 0.0], "goal_high": [0.3, 0.2]})
    problems = "\n".join(invariant_problems({"behaviour": behaviour}))
    assert "outside [0, 1]" in problems and "collision_low <= collision_rate" in problems
    assert "goal_low" not in problems


def test_result_checks_report_each_controlled_net():
    entropy = pd.DataFrame({"net_controlled": ["mc1", "mc2"], "compared_with": ["ng", "ng"],
                            "seeds_controlled_above": [3, 2], "n_seeds": [3, 3]})
    assert result_checks({"entropy": entropy}) == [
        "PASS: mc1 entropy above ng in 3/3 seeds", "FAIL: mc2 entropy above ng in 2/3 seeds"]


def test_command_line_fails_on_problems_and_in_strict_mode_on_results(tmp_path, capsys):
    from mcng.report.checks import main

    schema = {"tables": {"entropy": {"columns": {
        "net_controlled": "str", "compared_with": "str", "seeds_controlled_above": "int",
        "n_seeds": "int", "n_units": "int", "h_max": "float", "entropy_ng_mean": "float",
        "entropy_controlled_mean": "float", "entropy_controlled_min": "float",
        "entropy_controlled_max": "float"}}}}
    (tmp_path / "schema.yaml").write_text(yaml.safe_dump(schema))
    row = {"net_controlled": "mc", "compared_with": "ng", "seeds_controlled_above": 1,
           "n_seeds": 2, "n_units": 30, "h_max": np.log(30), "entropy_ng_mean": 3.0,
           "entropy_controlled_mean": 3.1, "entropy_controlled_min": 3.0,
           "entropy_controlled_max": 3.2}
    write(tmp_path, pd.DataFrame([row]), "entropy")
    args = [str(tmp_path), str(tmp_path / "schema.yaml")]
    assert main(args) == 0
    assert main([*args, "--strict"]) == 1
    assert "FAIL: mc entropy above ng in 1/2 seeds" in capsys.readouterr().out
    write(tmp_path, pd.DataFrame([{**row, "h_max": 9.0}]), "entropy")
    assert main(args) == 1


def test_verdicts_other_than_the_three_allowed_are_problems():
    from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE

    claims = pd.DataFrame({"id": ["a", "b", "c", "d"], "p_value": [0.01, 0.5, 0.2, 0.3],
                           "verdict": [SUPPORTED, NOT_SUPPORTED, UNDECIDABLE, UNDECIDABLE]})
    assert invariant_problems({"claims": claims}) == []
    claims.loc[3, "verdict"] = "supportd"
    assert invariant_problems({"claims": claims}) == [
        "claims.verdict: ['supportd'] in claims ['d'] is not one of "
        f"{[SUPPORTED, NOT_SUPPORTED, UNDECIDABLE]}"]


def test_the_verdict_vocabulary_is_the_reports():
    """The three verdicts are words the report and README use: pinned, not derived."""
    from mcng.experiment.verdicts import VERDICTS

    assert VERDICTS == ("supported", "not supported", "not decidable at this sample size")


def magnification_frame(alpha_smoothed_1d_m2):
    """A magnification table: smoothed and literal rows at both ends of the schedule."""
    rows = []
    for control in ("smoothed", "literal"):
        for lambda_final in (0.01, 1.0):
            for m, theory in ((0.0, 1 / 3), (2.0, 1.0)):
                measured = theory if m == 0.0 else 0.5  # the literal rule's kind of miss
                rows.append({"dim": 1, "control": control, "m": m, "lambda_final": lambda_final,
                             "alpha_theory": theory, "alpha_measured": measured})
    frame = pd.DataFrame(rows)
    claimed = ((frame["control"] == "smoothed") & (frame["lambda_final"] == 1.0)
               & (frame["m"] == 2.0))
    frame.loc[claimed, "alpha_measured"] = alpha_smoothed_1d_m2
    return frame


def test_magnification_check_passes_where_the_theory_holds():
    lines = result_checks({"magnification": magnification_frame(1.07)})
    # m = 0 under both rules and both ends, and the smoothed rule at lambda_f = 1: 5 rows.
    assert len(lines) == 5 and all(line.startswith("PASS") for line in lines), lines
    # The literal rule's and the faded smoothed rule's misses are reported, not failed.
    assert not any("literal rule, lambda_f = 1, 1-D, m = 2" in line for line in lines)


def test_magnification_check_fails_a_miss_of_065():
    lines = result_checks({"magnification": magnification_frame(1.0 - 0.65)})
    failed = [line for line in lines if line.startswith("FAIL")]
    assert len(failed) == 1 and "smoothed rule, lambda_f = 1, 1-D, m = 2" in failed[0]


def test_strict_mode_fails_on_a_magnification_miss(tmp_path):
    from mcng.report.checks import main

    frame = magnification_frame(0.35).assign(n_units=30, steps=1000, alpha_std=0.0,
                                             entropy=3.0, entropy_max=np.log(30), replicates=1,
                                             capped_fraction=0.0, units_fitted=26.0,
                                             diverged=0)
    write(tmp_path, frame, "magnification")
    schema = yaml.safe_load(open("workflow/schemas/tables.yaml", encoding="utf-8"))
    only = {"tables": {"magnification": schema["tables"]["magnification"]}}
    (tmp_path / "schema.yaml").write_text(yaml.safe_dump(only))
    args = [str(tmp_path), str(tmp_path / "schema.yaml")]
    assert main(args) == 0
    assert main([*args, "--strict"]) == 1
