"""Seeded streams and source-file tracking."""

import subprocess
import sys

from mcng.common.seeding import stream_int, stream_rng
from mcng.pipeline.sources import module_sources


def test_streams_are_reproducible_and_independent():
    a = stream_rng(3, "gas", "ng").random(4)
    assert (a == stream_rng(3, "gas", "ng").random(4)).all()
    assert not (a == stream_rng(3, "gas", "mcng1").random(4)).any()
    assert not (a == stream_rng(4, "gas", "ng").random(4)).any()


def test_stream_seed_is_the_same_in_another_process():
    code = "from mcng.common.seeding import stream_int; print(stream_int(7, 'collect'))"
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True).stdout.strip()
    assert int(other) == stream_int(7, "collect")


def test_module_sources_follow_imports_transitively():
    names = {path.name for path in module_sources("mcng.pipeline.config")}
    assert {"__init__.py", "config.py", "scenario.py"} <= names
    figure = {path.as_posix() for path in module_sources("mcng.report.figures.octagon")}
    assert any(p.endswith("mcng/report/figures/__init__.py") for p in figure)
    assert not any(p.endswith("mcng/gas.py") for p in figure)


def test_file_sources_include_the_script_and_what_it_imports(tmp_path):
    from mcng.pipeline.sources import file_sources

    script = tmp_path / "stage.py"
    script.write_text("import json\nfrom mcng.experiment.tables import entropy_table\n"
                      "from mcng.common import io\n")
    names = {path.name for path in file_sources(script)}
    # tables.py imports mcng.experiment.seedstats and .multiplicity inside a function: still
    # sources of the stage; it reads the kinds of net (mcng.learning.kinds), a light module.
    assert names == {"stage.py", "__init__.py", "tables.py", "entropy.py", "seedstats.py",
                     "multiplicity.py", "verdicts.py", "io.py", "kinds.py"}


def test_the_dimension_stage_reads_no_code_of_the_sensorimotor_learning_or_trials():
    """Guards what a code edit reruns: the dimension stage's code inputs are the modules its
    script imports, and the intermediate files' layouts it reads must not pull in the trial
    loop or the sensorimotor architecture (an edit of either would rerun every dimension and
    gas job)."""
    from pathlib import Path

    from mcng.pipeline.sources import file_sources

    script = Path(__file__).resolve().parents[2] / "workflow" / "scripts" / "dimension.py"
    names = {Path(source).as_posix().split("src/mcng/")[-1] for source in file_sources(script)}
    assert "pipeline/intermediates.py" in names
    assert not names & {"experiment/trials.py", "learning/sensorimotor.py"}
