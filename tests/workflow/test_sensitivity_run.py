"""The sensitivity run on the small config: what a variant plans, what it writes, and that a run
without variants plans what it always did.

The overlay has two axes of one variant each beside the default (the anticipation depth 3 and
the turn reward 0.8), so that the run on top of the finished small run stays short: the depth
variant runs only its trials, the reward variant its sensorimotor learning (replaying the
default's online steps rather than simulating them) and trials: the walks, dimensions and gases
take no reward, so every variant reuses the default's.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest
import yaml
from markupsafe import escape
from snakemake_runs import planned_jobs, snakemake
from workspace import make_workspace

from mcng.experiment.verdicts import VERDICTS
from mcng.report.checks import table_problems

pytestmark = pytest.mark.workflow

SEEDS = (0, 1)
NETS = ("ng", "mcng1", "mcng2", "mcng1_smoothed", "mcng2_smoothed")
AXES = {"depth": {"depth3": {"sensorimotor": {"depth": 3}}},
        "turn_reward": {"turn0.8": {"reward": {"turn": 0.8}}}}
# The claims a variant can change (the theory check's are never varied).
VARIED_SOURCES = ("entropy", "behaviour", "representation")


def sensitivity_overlay(workspace: Path, axes: dict = AXES) -> list[str]:
    """The --configfile arguments of the small config with the given sensitivity axes."""
    (workspace / "config/sensitivity-test.yaml").write_text(
        yaml.safe_dump({"sensitivity": {"axes": axes}}))
    return ["--configfile", "config/small.yaml", "config/sensitivity-test.yaml"]


def variant_jobs(rule: str, variant: str, nets: tuple[str, ...] | None = None,
                 seeds: tuple[int, ...] | None = SEEDS) -> list[tuple[str, str]]:
    if seeds is None:
        return [(f"sensitivity_{rule}", f"variant={variant}")]
    if nets is None:
        return [(f"sensitivity_{rule}", f"variant={variant}, seed={s}") for s in seeds]
    return [(f"sensitivity_{rule}", f"variant={variant}, seed={s}, net={n}")
            for s in seeds for n in nets]


def test_each_variant_plans_only_the_jobs_it_does_not_share_with_the_default(
        copy_of_small_run):
    planned = planned_jobs(copy_of_small_run, *sensitivity_overlay(copy_of_small_run))
    tables = [job for variant in ("depth3", "turn0.8")
              for rule in ("behaviour_table", "claims")
              for job in variant_jobs(rule, variant, seeds=None)]
    expected = (variant_jobs("trials", "depth3")
                + variant_jobs("train_sensorimotor", "turn0.8")
                + variant_jobs("trials", "turn0.8") + tables
                + [("sensitivity_table", ""), ("table_figure", "figure=sensitivity"),
                   # The report shows the config it ran with, and the new section.
                   ("report", ""), ("all", "")])
    assert planned == sorted(expected)


def test_without_variants_the_plan_is_the_plain_runs(tmp_path):
    """No sensitivity section, or an empty one: no job of a variant, no sensitivity table,
    and the same jobs either way."""
    workspace = make_workspace(tmp_path / "fresh")
    plain = planned_jobs(workspace)
    assert plain and not [job for job in plain
                          if "sensitivity" in job[0] + job[1] or "variant=" in job[1]]
    assert planned_jobs(workspace, *sensitivity_overlay(workspace, {})) == plain
    assert planned_jobs(workspace, *sensitivity_overlay(workspace, {"depth": {}})) == plain


def read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, encoding="utf-8", newline="") as handle:
        return list(csv.DictReader(handle))


def test_a_sensitivity_run_gives_every_claims_verdict_per_variant_and_a_report_section(
        small_run, copy_of_small_run):
    workspace = copy_of_small_run
    snakemake(workspace, "-j2", *sensitivity_overlay(workspace))
    tables = workspace / "reports/tables"
    assert table_problems(tables, workspace / "workflow/schemas/tables.yaml") == []
    claims = [row["id"] for row in read_csv(tables / "claims.csv")
              if row["source"] in VARIED_SOURCES]
    rows = read_csv(tables / "sensitivity.csv")
    assert [(row["id"], row["variant"]) for row in rows] == [
        (claim, variant) for claim in claims for variant in ("default", "depth3", "turn0.8")]
    assert {row["verdict"] for row in rows} <= set(VERDICTS)
    # The default's rows are the default's claims, untouched by the variants.
    default = {row["id"]: row["verdict"] for row in read_csv(tables / "claims.csv")}
    assert all(row["verdict"] == default[row["id"]] for row in rows
               if row["variant"] == "default")
    for name in ("claims", "behaviour", "trial_metrics", "entropy", "representation"):
        assert ((tables / f"{name}.csv").read_bytes()
                == (small_run / f"reports/tables/{name}.csv").read_bytes()), name
    # The variants' results live under their own directories; the depth variant reused the
    # default's sensorimotor learning.
    assert (workspace / "data/sensitivity/depth3/tables/claims.csv").is_file()
    assert not (workspace / "data/sensitivity/depth3/interim").exists()
    # The reward variant learned along the default's recorded online steps (the exploration
    # policy's path does not depend on the reward) instead of simulating them.
    for seed in SEEDS:
        log = (workspace / f"logs/sensitivity/turn0.8/train_sensorimotor/seed{seed}.log"
               ).read_text(encoding="utf-8")
        for net in NETS:
            default = f"data/interim/seed{seed}/sensorimotor_{net}.npz"
            assert f"{net} online: replayed 600 transitions from {default}" in log, log
            assert (workspace / "data/sensitivity/turn0.8" / default.split("/", 1)[1]).is_file()
    summary = read_csv(tables / "sensitivity_summary.csv")
    assert [row["id"] for row in summary] == claims
    page = (workspace / "reports/report.html").read_text(encoding="utf-8")
    assert "Sensitivity: the choices the paper leaves open" in page
    assert all(str(escape(row["summary"])) in page for row in summary)
    assert (workspace / "reports/figures/sensitivity.png").stat().st_size > 0


# The contrast's grid in little: two depths (the default's 5 and 3) by two collision penalties
# (the default's -1 and -5).
# The little grid's second depth is the run's own (the small config keeps the default's), so
# one grid point is the default run.
DEPTH = yaml.safe_load((Path(__file__).resolve().parents[2] / "config/config.yaml").read_text()
                       )["sensorimotor"]["depth"]
GRID = {"depth": {"sensorimotor.depth": [3, DEPTH]},
        "collision": {"reward.collision": [-1.0, -5.0]}}
GRID_VARIANTS = ("depth3_collision-1", "depth3_collision-5", f"depth{DEPTH}_collision-1",
                 f"depth{DEPTH}_collision-5")


def grid_overlay(workspace: Path) -> list[str]:
    """The --configfile arguments of the small config with the little grid."""
    # In the grid's order: its first axis is the contrast's x.
    (workspace / "config/contrast-test.yaml").write_text(
        yaml.safe_dump({"sensitivity": {"grid": GRID}}, sort_keys=False))
    return ["--configfile", "config/small.yaml", "config/contrast-test.yaml"]


def test_the_grid_plans_only_the_trials_and_one_replay_per_penalty(copy_of_small_run):
    """Guards the grid's plan on a finished run: every depth runs only its trials (and its
    behaviour table); the penalty -5 replays the default's online steps once, for both depths;
    the grid point at the default's depth and penalty is the default run; no claims per variant
    and no sensitivity table."""
    planned = planned_jobs(copy_of_small_run, *grid_overlay(copy_of_small_run))
    own = [name for name in GRID_VARIANTS if name != f"depth{DEPTH}_collision-1"]
    expected = (variant_jobs("train_sensorimotor", "depth3_collision-5")
                + [job for name in own for job in variant_jobs("trials", name)]
                + [job for name in own for job in variant_jobs("behaviour_table", name,
                                                               seeds=None)]
                + [("contrast_table", ""), ("table_figure", "figure=contrast"),
                   ("report", ""), ("all", "")])
    assert planned == sorted(expected)


def test_a_contrast_run_writes_the_contrast_table_and_its_report_section(copy_of_small_run):
    workspace = copy_of_small_run
    snakemake(workspace, "-j2", *grid_overlay(workspace))
    tables = workspace / "reports/tables"
    assert table_problems(tables, workspace / "workflow/schemas/tables.yaml") == []
    rows = read_csv(tables / "contrast.csv")
    assert {row["variant"] for row in rows} == set(GRID_VARIANTS)
    assert {(row["net"], row["reference"]) for row in rows} == {("mcng1", "ng"), ("mcng2", "ng")}
    assert {row["side"] for row in rows} == {"left", "right"}
    assert len(rows) == len(GRID_VARIANTS) * 2 * 2
    # The default depth's penalty -1 point is the default run's own behaviour.
    default = {(row["net"], row["side"]): float(row["collision_rate"])
               for row in read_csv(tables / "behaviour.csv")}
    point = [row for row in rows if row["variant"] == f"depth{DEPTH}_collision-1"]
    assert all(abs(float(row["net_rate"]) - default[(row["net"], row["side"])]) < 1e-6
               for row in point)
    # The penalty's depths learned along one replayed path: DEPTH's trials read depth 3's
    # sensorimotor learning, and it has none of its own.
    assert not (workspace / f"data/sensitivity/depth{DEPTH}_collision-5/interim").exists()
    assert not (workspace / "data/sensitivity/depth3_collision-1/interim").exists()
    summary = read_csv(tables / "contrast_summary.csv")
    assert len(summary) == 2 * 2 * 2
    page = (workspace / "reports/report.html").read_text(encoding="utf-8")
    assert "The contrast over the planner" in page
    assert "Sensitivity: the choices the paper leaves open" not in page
    assert all(str(escape(row["summary"])) in page for row in summary)
    assert (workspace / "reports/figures/contrast.png").stat().st_size > 0


# The constants map in little: eps0 at the default's and ten times it, by the default's cap and
# none; the point at the default's two is the default run.
CONSTANTS = {"eps0_": {"gas.eps0": [1.0, 10.0]}, "cap": {"gas.eps_max": [0.9, None]}}
CONSTANTS_VARIANTS = ("eps0_10_cap0.9", "eps0_1_capnone", "eps0_10_capnone")


def constants_overlay(workspace: Path) -> list[str]:
    """The --configfile arguments of the small config with the little constants map."""
    (workspace / "config/constants-test.yaml").write_text(
        yaml.safe_dump({"sensitivity": {"constants": CONSTANTS}}, sort_keys=False))
    return ["--configfile", "config/small.yaml", "config/constants-test.yaml"]


def test_the_constants_map_plans_only_gases_tables_and_the_theory_check(copy_of_small_run):
    """Guards the map's cheapness on a finished run: a variant trains its gases (one job per
    seed: the literal nets and their plain net), makes its entropy and representation tables
    and runs the theory check under the literal rule at its own lambda_final; no sensorimotor
    learning, trials, behaviour table or claims per variant, and the default's point is the
    default run (its literal case at the gas section's lambda_final, which the small config's
    theory check does not run, is the default's own job)."""
    planned = planned_jobs(copy_of_small_run, *constants_overlay(copy_of_small_run))
    lambda_final = yaml.safe_load(
        (copy_of_small_run / "config/config.yaml").read_text())["gas"]["lambda_final"]
    theory = f"control=literal, lambda_final={float(lambda_final)}"
    expected = ([("constants_train_gas", f"variant={name}, seed={seed}")
                 for name in CONSTANTS_VARIANTS for seed in SEEDS]
                + [job for name in CONSTANTS_VARIANTS
                   for rule in ("entropy_table", "sensory_statistics")
                   for job in variant_jobs(rule, name, seeds=None)]
                + [("sensitivity_magnification_cases", f"variant={name}, {theory}")
                   for name in CONSTANTS_VARIANTS]
                + [("magnification_cases", theory), ("constants_table", ""),
                   ("table_figure", "figure=constants"), ("report", ""), ("all", "")])
    assert planned == sorted(expected)
