"""The workflow's guarantees, on the small config.

One full run (the ``small_run`` fixture, -j2) is shared; tests that rerun or change things work
on private copies of it.
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import time
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
import yaml
from bad_configs import WORKFLOW_EDITS, WORKFLOW_KINDS
from snakemake_runs import planned_jobs, snakemake, snakemake_popen
from workspace import make_workspace

from mcng.common.io import load_npz, save_npz
from mcng.pipeline.config import load_config
from mcng.report.checks import result_checks, table_problems

pytestmark = pytest.mark.workflow

TABLES = ["entropy.csv", "entropy_by_seed.csv", "magnification.csv", "behaviour.csv",
          "behaviour_by_seed.csv", "figure3_counts.csv", "claims.csv", "trial_metrics.csv",
          "sensory.csv", "clearance_histogram.csv", "representation.csv",
          "representation_by_seed.csv"]


def output_digests(workspace: Path) -> dict[str, tuple[float, str]]:
    """Modification time and content hash of every generated file."""
    digests = {}
    for top in ("data/raw", "data/interim", "data/processed", "reports"):
        for path in sorted((workspace / top).rglob("*")):
            if path.is_file():
                digests[str(path.relative_to(workspace))] = (
                    path.stat().st_mtime, hashlib.sha256(path.read_bytes()).hexdigest())
    return digests


def test_random_walk_has_the_documented_shapes_and_ranges(small_run):
    config = load_config([small_run / "config/config.yaml", small_run / "config/small.yaml"])
    n = config["collect"]["transitions"]
    for seed in config["seeds"]:
        walk = load_npz(small_run / f"data/raw/seed{seed}/random_walk.npz")
        expected = {"observations": ((n, 8), np.float32), "next_observations": ((n, 8),
                    np.float32), "actions": ((n,), np.int8),
                    "collisions": ((n,), np.bool_), "poses": ((n, 3), np.float64),
                    "next_poses": ((n, 3), np.float64)}
        assert {k: (v.shape, v.dtype) for k, v in walk.items()} == expected
        for key in ("observations", "next_observations"):
            assert walk[key].min() >= 0.0 and walk[key].max() <= 1.0
            assert walk[key].std(axis=0).min() > 0.0  # every field sees obstacles sometimes
        assert set(np.unique(walk["actions"])) == {0, 1, 2}
        assert 0 < walk["collisions"].sum() < n
        # A walk: each step starts where the last one ended, except after a respawn.
        continued = (walk["poses"][1:] == walk["next_poses"][:-1]).all(axis=1)
        assert continued.mean() > 0.8
        np.testing.assert_array_equal(walk["observations"][1:][continued],
                                      walk["next_observations"][:-1][continued])


def test_tables_have_declared_columns_and_hold_the_invariants(small_run):
    tables = small_run / "reports/tables"
    assert table_problems(tables, small_run / "workflow/schemas/tables.yaml") == []


def test_magnification_control_raises_the_entropy_for_every_seed(small_run):
    import pandas as pd

    lines = result_checks({"entropy": pd.read_csv(small_run / "reports/tables/entropy.csv")})
    assert lines and all(line.startswith("PASS") for line in lines), lines


class _TableParser(HTMLParser):
    """Collects tables marked with data-source and every external reference."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, list[list[str]]] = {}
        self.references: list[str] = []
        self._table: list[list[str]] | None = None
        self._cell: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        attributes = dict(attrs)
        for key in ("src", "href"):
            if key in attributes:
                self.references.append(attributes[key] or "")
        if tag == "table" and "data-source" in attributes:
            self._table = self.tables.setdefault(attributes["data-source"], [])
        elif tag == "tr" and self._table is not None:
            self._table.append([])
        elif tag in ("td", "th") and self._table is not None:
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None and self._table is not None:
            self._table[-1].append("".join(self._cell))
            self._cell = None
        elif tag == "table":
            self._table = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def test_report_is_self_contained_and_its_tables_match_the_csv_files(small_run):
    import csv

    page = (small_run / "reports/report.html").read_text(encoding="utf-8")
    parser = _TableParser()
    parser.feed(page)
    assert parser.references, "the report embeds its figures"
    assert all(ref.startswith(("data:image/png;base64,", "data:image/gif;base64,", "#"))
               for ref in parser.references), [r[:60] for r in parser.references]
    # One animation per configured net.
    gifs = sum(ref.startswith("data:image/gif") for ref in parser.references)
    assert gifs == len(ALL_NETS)
    assert "url(" not in page and "@import" not in page
    for name in set(TABLES) - {"trial_metrics.csv"}:
        with open(small_run / "reports/tables" / name, encoding="utf-8", newline="") as handle:
            assert parser.tables[name] == list(csv.reader(handle)), name
    for section in ("Summary", "Table 1", "Correlation dimension", "magnification theory",
                    "Figure 2", "Figure 3", "camera", "sensory statistics", "Provenance",
                    "Package versions", "Stage run times", "Configuration", "Figure 3, alive",
                    "The paper's single trials, counted"):
        assert section in page, section
    assert "scenario <strong>paper</strong>" in page  # the report names the world it ran


def test_the_claims_table_holds_every_stages_verdicts_with_unit_and_count(small_run):
    import csv

    with open(small_run / "reports/tables/claims.csv", encoding="utf-8", newline="") as handle:
        claims = {row["id"]: row for row in csv.DictReader(handle)}
    assert {row["source"] for row in claims.values()} == {"entropy", "magnification",
                                                          "behaviour", "representation"}
    # Issue 9's verdict, one row per controlled net against its plain counterpart.
    representation = [row for row in claims.values() if row["source"] == "representation"]
    assert len(representation) == len(CONTROLLED_NETS)
    assert all(row["unit"] == "seed" and row["unit_count"] == "2" for row in representation)
    # Item 4 of issue 11: the implied and so far untested claims, each with a verdict.
    for claim_id, status in (("ng_passes_left", "implied"), ("mcng1_passes_left", "implied"),
                             ("safe_situations_collision_free", "stated"),
                             ("mcng2_codes_the_wall_as_free_space_right", "stated")):
        row = claims[claim_id]
        assert row["status"] == status and row["unit"] == "seed"
        assert row["unit_count"] == "2"  # the small config's two seeds
        assert row["verdict"] in ("supported", "not supported",
                                  "not decidable at this sample size"), row


def test_the_perfect_map_runs_through_learning_trials_and_behaviour_but_has_no_gas(small_run):
    """The perfect-map control (map: perfect) skips the gas stages but is learned, tried and
    tabled like every net; the tables of the gases (Table 1, the representation) leave it out."""
    import csv

    for seed in SEEDS:
        interim = small_run / f"data/interim/seed{seed}"
        assert not (interim / "gas_perfect.npz").exists()
        architecture = load_npz(interim / "sensorimotor_perfect.npz")
        # 3^5 cells, learned from the random walk's transitions and the online steps.
        assert architecture["visits"].shape == (243, 3)
        config = load_config([small_run / "config/config.yaml",
                              small_run / "config/small.yaml"])
        assert architecture["visits"].sum() == (config["collect"]["transitions"]
                                               + config["sensorimotor"]["online_steps"])
        assert (small_run / f"data/processed/seed{seed}/trials_perfect.csv").is_file()
    tables = small_run / "reports/tables"

    def nets_of(name: str) -> set[str]:
        with open(tables / name, encoding="utf-8", newline="") as handle:
            return {row.get("net") or row.get("net_controlled") for row in csv.DictReader(handle)}

    assert {"left", "right", "safe"} <= {row["side"] for row in csv.DictReader(
        open(tables / "behaviour.csv", encoding="utf-8", newline="")) if row["net"] == "perfect"}
    assert "perfect" in nets_of("behaviour_by_seed.csv") and "perfect" in nets_of(
        "trial_metrics.csv")
    for name in ("entropy_by_seed.csv", "representation.csv", "representation_by_seed.csv"):
        assert "perfect" not in nets_of(name), name


def test_a_finished_run_has_nothing_to_do(copy_of_small_run):
    assert planned_jobs(copy_of_small_run) == []


def edit_overlay(workspace: Path, edit: dict) -> str:
    path = workspace / "config" / "edit.yaml"
    path.write_text(yaml.safe_dump(edit))
    return str(path.relative_to(workspace))


TABLE_STAGES = ["entropy_table", "gas_figures", "behaviour_table", "behaviour_figures",
                "sensory_statistics", "claims", "summary", "report", "all"]
# The section list's figures drawn from a table (the table_figure rule), one job each.
BEHAVIOUR_FIGURE = ("table_figure", "figure=behaviour_stats")
MAGNIFICATION_FIGURE = ("table_figure", "figure=magnification")
# Figure 3 as GIFs, one job per net; a trials file of the figure seed changes all of them (one
# trials job per seed writes every net's).
ANIMATIONS = [("animation", f"net={net}") for net in ("ng", "mcng1", "mcng2", "mcng1_smoothed",
                                                      "mcng2_smoothed")]
TABLE_JOBS = [(r, "") for r in TABLE_STAGES] + [BEHAVIOUR_FIGURE] + ANIMATIONS
SEEDS = (0, 1)
# One train_sensorimotor job per seed learns every net's architecture: an edit that retrains a
# net reruns it for the seed.
SENSORIMOTOR = [("train_sensorimotor", f"seed={seed}") for seed in SEEDS]
# Likewise one train_gas job per seed trains every net.
GASES = [("train_gas", f"seed={seed}") for seed in SEEDS]
LITERAL_NETS = ["mcng1", "mcng2"]
SMOOTHED_NETS = ["mcng1_smoothed", "mcng2_smoothed"]
CONTROLLED_NETS = LITERAL_NETS + SMOOTHED_NETS
ALL_NETS = ["ng", *CONTROLLED_NETS]
# The small config's theory check: its cases under each rule, at lambda_f = 1.
MAGNIFICATION_CASES = {rule: [("magnification_cases", f"control={rule}, lambda_final=1.0")]
                       for rule in ("literal", "smoothed")}


def jobs(rule: str, nets=None, seeds=SEEDS) -> list[tuple[str, str]]:
    if nets is None:
        return [(rule, f"seed={s}") for s in seeds]
    return [(rule, f"seed={s}, net={n}") for s in seeds for n in nets]


RERUNS = {
    "mcNG2's steps": (
        {"nets": {"mcng2": {"steps": 30000}}},
        GASES + SENSORIMOTOR + jobs("trials")
        + TABLE_JOBS),
    "the dimension's radii": (
        {"dimension": {"n_radii": 30}},
        jobs("dimension") + jobs("dimension_figure", seeds=SEEDS[:1])
        + GASES + SENSORIMOTOR + jobs("trials") + TABLE_JOBS),
    "the trials' step limit": (
        {"trials": {"max_steps": 70}},
        jobs("trials")
        + [(r, "") for r in ("planner_criterion", "behaviour_table", "behaviour_figures",
                              "claims", "summary", "report", "all")]
        + [BEHAVIOUR_FIGURE] + ANIMATIONS),
    "the anticipation depth (the exploration policy's learning does not read it)": (
        {"sensorimotor": {"depth": 3}},
        jobs("trials")
        + [(r, "") for r in ("behaviour_table", "behaviour_figures", "claims", "summary", "report",
                              "all")]
        + [BEHAVIOUR_FIGURE] + ANIMATIONS),
    "the magnification check": (
        {"magnification": {"replicates": 2}},
        MAGNIFICATION_CASES["literal"] + MAGNIFICATION_CASES["smoothed"]
        + [("magnification_check", ""), MAGNIFICATION_FIGURE, ("claims", ""), ("summary", ""),
           ("report", ""), ("all", "")]),
    "the smoothed nets' schedule": (
        {"nets": {net: {"lambda_final": 0.5} for net in SMOOTHED_NETS}},
        GASES + SENSORIMOTOR + jobs("trials")
        + TABLE_JOBS),
    "the literal nets' schedule": (
        {"nets": {net: {"lambda_final": 0.02} for net in LITERAL_NETS}},
        GASES + SENSORIMOTOR + jobs("trials") + TABLE_JOBS),
    "the literal rule's eps0": (
        {"gas": {"eps0": 0.5}},
        GASES + SENSORIMOTOR + jobs("trials")
        + MAGNIFICATION_CASES["literal"] + [("magnification_check", ""), MAGNIFICATION_FIGURE]
        + TABLE_JOBS),
    # The walk records no rewards, and the gases do not read them: the learning and the trials
    # rerun, and what reads the trials; the walks, dimensions and gases do not.
    "the collision reward": (
        {"reward": {"collision": -2.0}},
        SENSORIMOTOR + jobs("trials")
        + [(r, "") for r in ("planner_criterion", "behaviour_table", "behaviour_figures",
                              "claims", "summary", "report", "all")]
        + [BEHAVIOUR_FIGURE] + ANIMATIONS),
    # eps_max bounds a controlled local rate: the seed's gas job reruns (a plain NG's settings
    # in it do not change, tests/unit/test_stages.py), but no walk or dimension; the theory
    # check runs under both rules and reads it.
    "the control's rate bound": (
        {"gas": {"eps_max": 0.8}},
        GASES + SENSORIMOTOR + jobs("trials")
        + MAGNIFICATION_CASES["literal"] + MAGNIFICATION_CASES["smoothed"]
        + [("magnification_check", ""), MAGNIFICATION_FIGURE] + TABLE_JOBS),
    # The perfect-map control has no gas: its settings rerun the learning and the trials, and
    # what reads the trials, never a gas job or the tables of the gases.
    "the perfect map's bins": (
        {"nets": {"perfect": {"edges_steps": [1, 4]}}},
        SENSORIMOTOR + jobs("trials")
        + [(r, "") for r in ("behaviour_table", "behaviour_figures", "claims", "summary",
                              "report", "all")]
        + [BEHAVIOUR_FIGURE] + ANIMATIONS),
    "a value set to what it was": ({"trials": {"max_steps": 80}}, []),
}


@pytest.mark.parametrize("edit", list(RERUNS), ids=list(RERUNS))
def test_a_config_edit_reruns_exactly_what_depends_on_it(copy_of_small_run, edit):
    overlay, expected = RERUNS[edit]
    planned = planned_jobs(copy_of_small_run, "--configfile", "config/small.yaml",
                           edit_overlay(copy_of_small_run, overlay))
    assert planned == sorted(expected)


@pytest.mark.parametrize(("kind", "edit", "key"), WORKFLOW_EDITS, ids=WORKFLOW_KINDS)
def test_a_bad_config_is_refused_before_any_job_and_touches_nothing(copy_of_small_run, kind,
                                                                     edit, key):
    workspace = copy_of_small_run
    config = load_config([workspace / "config/config.yaml", workspace / "config/small.yaml"])
    edit(config)
    (workspace / "config/bad.yaml").write_text(yaml.safe_dump(config))
    before = output_digests(workspace)
    result = snakemake(workspace, "-j2", "--replace-workflow-config", "--configfile",
                       "config/bad.yaml", check=False, timeout=120)
    assert result.returncode != 0
    message = result.stdout + result.stderr
    assert "invalid configuration" in message and key in message, message[-2000:]
    assert "Job " not in message and "rule " not in message
    assert output_digests(workspace) == before


def _truncate(path: Path) -> None:
    path.write_bytes(path.read_bytes()[:100])


def _nan_inside(path: Path) -> None:
    arrays = load_npz(path)
    arrays["prototypes"][4, 2] = np.nan
    save_npz(path, arrays)


@pytest.mark.parametrize(("damage", "problem"), [
    (_truncate, "unreadable"),
    # Well-formed, a NaN inside: it used to pass the layout check and fail later, unnamed.
    (_nan_inside, "'prototypes' holds NaN at index (4, 2)"),
], ids=["truncated", "NaN inside"])
def test_a_damaged_intermediate_is_named_in_the_log_of_the_stage_that_reads_it(
        copy_of_small_run, damage, problem):
    """A damaged gas archive: the stage reading it fails with the file's name, what is wrong
    and what to do, in its own log (not only on Snakemake's terminal)."""
    workspace = copy_of_small_run
    gas = workspace / "data/interim/seed0/gas_ng.npz"
    damage(gas)
    target = "data/interim/seed0/sensorimotor_ng.npz"
    result = snakemake(workspace, "-j1", target, check=False, timeout=300)
    assert result.returncode != 0
    log = (workspace / "logs/train_sensorimotor/seed0.log").read_text()
    assert "Traceback" in log and "IntermediateError" in log, log
    assert f"{gas.relative_to(workspace)}: damaged trained gas ({problem}" in log, log
    assert "delete data/interim/seed0/gas_ng.npz and run the workflow again" in log


def test_a_claim_with_an_unknown_direction_is_refused_before_any_job(copy_of_small_run):
    workspace = copy_of_small_run
    claims = workspace / "data/paper/behaviour_claims.yaml"
    claims.write_text(claims.read_text().replace("direction: greater", "direction: up", 1))
    before = output_digests(workspace)
    result = snakemake(workspace, "-j2", check=False, timeout=120)
    message = result.stdout + result.stderr
    assert result.returncode != 0
    assert "claim 'ng_collides_right': direction must be one of" in message, message[-2000:]
    assert "Job " not in message and output_digests(workspace) == before


def test_a_claim_naming_a_net_that_is_not_configured_is_refused_before_any_job(
        copy_of_small_run):
    """The claims file's nets checked against the config's when the workflow loads: a typo in
    one of two pooled nets used to drop that net from the claim silently."""
    workspace = copy_of_small_run
    claims = workspace / "data/paper/behaviour_claims.yaml"
    text = claims.read_text()
    assert "nets: [mcng1, mcng2]" in text
    claims.write_text(text.replace("nets: [mcng1, mcng2]", "nets: [mcng1, mcgn2]", 1))
    before = output_digests(workspace)
    result = snakemake(workspace, "-j2", check=False, timeout=120)
    message = result.stdout + result.stderr
    assert result.returncode != 0
    assert ("claim 'controlled_less_curved': nets[1]: unknown net 'mcgn2' (configured: ng, "
            "mcng1, mcng2, mcng1_smoothed, mcng2_smoothed, perfect)") in message, message[-2000:]
    assert "Job " not in message and output_digests(workspace) == before


def table_bytes(workspace: Path) -> dict[str, bytes]:
    return {name: (workspace / "reports/tables" / name).read_bytes() for name in TABLES}


def wait_until_stage_runs(workspace: Path, process: subprocess.Popen[str], stage: str,
                          since: float) -> None:
    """Return once ``process`` is in the middle of a job of ``stage``: one of its logs was
    written after ``since`` (a rerun of an interrupted job writes the same log again)."""
    deadline = time.monotonic() + 300
    logs = workspace / "logs" / stage
    while not any(path.stat().st_mtime >= since for path in logs.rglob("*.log")):
        assert process.poll() is None, process.stdout.read()
        assert time.monotonic() < deadline, f"no {stage} job started"
        time.sleep(0.05)


def output_files(workspace: Path) -> dict[str, bytes]:
    """Every file at an output path (not the writers' hidden temporary files), with its bytes."""
    return {str(path.relative_to(workspace)): path.read_bytes()
            for top in ("data/raw", "data/interim", "data/processed", "reports")
            for path in sorted((workspace / top).rglob("*"))
            if path.is_file() and not path.name.startswith(".")}


def assert_only_complete_outputs(workspace: Path, finished: dict[str, bytes]) -> None:
    assert not (workspace / "reports/report.html").exists()
    assert not list(workspace.rglob(".*.tmp")), "a partial output was left behind"
    left = output_files(workspace)
    assert left and all(content == finished[name] for name, content in left.items())


def test_a_run_one_job_at_a_time_stopped_thrice_resumes_to_the_tables_of_the_j2_run(
        small_run, tmp_path):
    """One workspace, run with -j1, stopped three times in three stages, then finished by a
    plain rerun: the tables are those of the uninterrupted -j2 run, byte for byte.

    Ctrl-C while a gas trains and SIGTERM while the sensorimotor learning runs: each run stops
    with an error and leaves at every output path a complete file or nothing.  Then a power cut
    while the trials run: frozen (SIGSTOP), the run is alive and a second run is refused by
    Snakemake's lock; killed with its jobs (SIGKILL), it leaves the locks behind, so a plain
    rerun is refused too, until ``snakemake --unlock``; then a rerun finishes.  (One job at a
    time and a resumed run are checked in one go.  The targets are the tables: the figures,
    animations and report only draw them, and one at a time they would add a minute.)
    """
    workspace = make_workspace(tmp_path / "stopped")
    finished = output_files(small_run)
    targets = [f"reports/tables/{name}" for name in TABLES]
    # A Ctrl-C at a terminal reaches the run and its job (the terminal's process group); a
    # SIGTERM (a scheduler stopping it) reaches Snakemake alone.
    for signum, stage, group in ((signal.SIGINT, "train_gas", True),
                                 (signal.SIGTERM, "train_sensorimotor", False)):
        since = time.time()
        process = snakemake_popen(workspace, "-j1", *targets, new_session=True)
        wait_until_stage_runs(workspace, process, stage, since)
        if group:
            os.killpg(process.pid, signum)
        else:
            process.send_signal(signum)
        output, _ = process.communicate(timeout=120)
        assert process.returncode != 0, output[-3000:]
        assert_only_complete_outputs(workspace, finished)

    since = time.time()
    process = snakemake_popen(workspace, "-j1", *targets, new_session=True)
    lock_dir = workspace / ".snakemake/locks"
    try:
        wait_until_stage_runs(workspace, process, "trials", since)
        os.killpg(process.pid, signal.SIGSTOP)
        locks = sorted(lock_dir.iterdir())
        assert locks
        assert_refused_by_the_lock(snakemake(workspace, "-j2", *targets, check=False))
        assert sorted(lock_dir.iterdir()) == locks
    finally:
        # Like a power cut: the run and its jobs die at once, with no chance to clean up.
        os.killpg(process.pid, signal.SIGKILL)
        process.communicate(timeout=60)
    assert sorted(lock_dir.iterdir()) == locks, "SIGKILL leaves Snakemake's locks behind"
    assert_only_complete_outputs(workspace, finished)
    assert_refused_by_the_lock(snakemake(workspace, "-j1", *targets, check=False))

    snakemake(workspace, "--unlock")
    assert not lock_dir.exists() or not any(lock_dir.iterdir())
    snakemake(workspace, "-j1", *targets)
    assert table_bytes(workspace) == table_bytes(small_run)


def assert_refused_by_the_lock(result: subprocess.CompletedProcess[str]) -> None:
    """A run that Snakemake refused because another run holds (or held) the directory."""
    message = result.stdout + result.stderr
    assert result.returncode != 0, message[-3000:]
    assert "Directory cannot be locked" in message and "--unlock" in message, message[-3000:]


def test_the_neuron_sweep_reruns_the_per_seed_jobs_and_adds_its_own(copy_of_small_run):
    planned = planned_jobs(copy_of_small_run, "--configfile", "config/small.yaml",
                           "config/sweep-neurons.yaml")
    new_nets = [f"{net}_n{n}" for net in ALL_NETS for n in (10, 20, 50, 80)]
    assert len(new_nets) == 20
    # One gas, one sensorimotor and one trials job per seed runs every net: they rerun for the
    # new nets, and with them every stage that reads a trials file (Figure 3's animations too);
    # no walk or dimension does.
    expected = GASES + SENSORIMOTOR + jobs("trials")
    expected += [*TABLE_JOBS, ("sweep_table", ""), ("table_figure", "figure=sweep")]
    assert planned == sorted(expected)


def test_a_sweep_run_puts_its_table_figure_and_answer_in_the_report(copy_of_small_run):
    import csv

    workspace = copy_of_small_run
    # The paper's question is about mcNG2: a sweep of it and of the plain net it is compared
    # with is two fifths of a full one.
    overlay = edit_overlay(workspace, {"sweep": {"n_units": [10, 30, 50],
                                                 "nets": ["ng", "mcng2"]}})
    snakemake(workspace, "-j2", "--configfile", "config/small.yaml", overlay)
    tables = workspace / "reports/tables"
    assert table_problems(tables, workspace / "workflow/schemas/tables.yaml") == []
    with open(tables / "sweep.csv", encoding="utf-8", newline="") as handle:
        sweep = list(csv.reader(handle))
    assert len(sweep) == 1 + 2 * 3  # header, NG and mcNG2 at three sizes
    parser = _TableParser()
    page = (workspace / "reports/report.html").read_text(encoding="utf-8")
    parser.feed(page)
    assert parser.tables["sweep.csv"] == sweep
    assert "Sweep: the number of neurons" in page and "<strong>Answer.</strong>" in page
    assert (workspace / "reports/figures/sweep.png").stat().st_size > 0


def test_snakemake_lint_finds_nothing_but_the_missing_conda_environments(tmp_path):
    """`snakemake --lint` on the small config with every sensitivity variant (so that the
    variants' rules are linted too); only its advice to declare a conda environment or a
    container per rule is left, which this project cannot test."""
    workspace = make_workspace(tmp_path / "lint")
    result = snakemake(workspace, "--lint", "--configfile", "config/small.yaml",
                       "config/sensitivity.yaml", check=False, timeout=120)
    lints = [line.strip() for line in (result.stdout + result.stderr).splitlines()
             if line.startswith("    * ")]
    assert lints, "the conda advice is expected: is --lint still linting?"
    assert {lint for lint in lints
            if not lint.startswith("* Specify a conda environment")} == set()


def test_the_beyond_overlay_learns_while_acting_and_its_curve_ends_at_the_trials(
        copy_of_small_run):
    """Guards the overlay of the paper's open problems: on top of the default run it trains the
    utility net and runs the acting stages, no walk or dimension again; the paper's Table 1 is
    untouched; and each net's learning curve at the whole life is the trials stage's result
    from the same starts (the curve's closed-set nets retrained on the walk's first steps, the
    acting nets' copies, tried as the trials stage tries them)."""
    import pandas as pd

    from mcng.experiment.trials import trial_endings

    workspace = copy_of_small_run
    overlay = ("--configfile", "config/small.yaml", "config/beyond.yaml")
    planned = planned_jobs(workspace, *overlay)
    assert not {rule for rule, _ in planned} & {"collect", "dimension"}
    assert set(jobs("learn_while_acting")) | set(jobs("learning_curve")) <= set(planned)
    table_1 = (workspace / "reports/tables/entropy.csv").read_bytes()
    snakemake(workspace, "-j2", *overlay)
    assert (workspace / "reports/tables/entropy.csv").read_bytes() == table_1
    config = load_config([workspace / "config/config.yaml", workspace / "config/small.yaml",
                          workspace / "config/beyond.yaml"])
    life = config["collect"]["transitions"] + config["sensorimotor"]["online_steps"]
    for seed in config["seeds"]:
        curve = pd.read_csv(workspace / f"data/processed/seed{seed}/learning_curve.csv")
        whole = curve[curve["steps"] == life].set_index(["net", "side"])["collisions"]
        assert sorted(curve["net"].unique()) == sorted(
            [*config["learning_curve"]["nets"], "ng_acting", "mcng1_acting"])
        for net in curve["net"].unique():
            trials = pd.read_csv(workspace / f"data/processed/seed{seed}/trials_{net}.csv")
            collided, _ = trial_endings({"step": trials["step"].to_numpy(),
                                         "collision": trials["collision"].to_numpy(),
                                         "goal_reached": trials["goal_reached"].to_numpy()})
            sides = trials.loc[trials["step"] == 0, "side"].to_numpy()
            for side in ("left", "right"):
                assert whole[(net, side)] == collided[sides == side].sum(), (seed, net, side)
