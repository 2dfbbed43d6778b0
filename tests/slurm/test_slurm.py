"""The small pipeline through a real single-node SLURM gives the local run's tables.

All the work is in run_slurm_test.sh (bash: it brings SLURM up and down as root); this only
runs it, so that the README's test command covers it, and gives it the session's local run of
the small config (the workflow tests' ``small_run``) to start from and compare with instead of
a second one.
It needs root and apt-get (slurm_up.sh installs and starts SLURM), so without them it is
skipped; MCNG_SKIP_SLURM=1 skips it on purpose.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.slurm

SCRIPT = Path(__file__).resolve().parent / "run_slurm_test.sh"
# What goes through SLURM here: one seed's results, remade in a copy of the session's finished
# small run (``small_run``) from which they are removed, and the tables that read them -- every
# kind of job: per seed (collect, dimension), per net (train_gas, train_sensorimotor), per seed
# for all nets (trials) and across seeds (the two table stages), 15 of the small run's 46 jobs.
# Each SLURM job starts Snakemake twice (sbatch, then srun), seconds of overhead that CI pays
# for every one: the second seed, the figures, the theory check and the report would only add
# jobs of kinds already covered.  The script alone (`bash tests/slurm/run_slurm_test.sh`) runs
# the whole pipeline in a fresh workspace.
TARGETS = ["reports/tables/entropy.csv", "reports/tables/behaviour.csv"]
REMAKE = ["data/raw/seed0", "data/interim/seed0", "data/processed/seed0"]
# The SLURM run alone: about 2 minutes on an idle 2-core machine (4 when shared); a hung run
# must not hold CI for ever.
TIMEOUT = float(os.environ.get("MCNG_SLURM_TEST_TIMEOUT", "480"))


def skip_reason() -> str | None:
    if os.environ.get("MCNG_SKIP_SLURM") == "1":
        return "MCNG_SKIP_SLURM=1"
    if os.geteuid() != 0:
        return "needs root: tests/slurm/slurm_up.sh installs and starts SLURM and munge"
    if shutil.which("apt-get") is None:
        return "needs apt-get: tests/slurm/slurm_up.sh installs slurm-wlm and munge with it"
    return None


@pytest.mark.skipif(skip_reason() is not None, reason=f"SLURM test skipped: {skip_reason()}")
def test_small_pipeline_through_slurm_gives_the_local_tables(small_run, capsys):
    env = dict(os.environ, PYTHON=sys.executable, MCNG_SLURM_REFERENCE=str(small_run),
               MCNG_SLURM_TARGETS=" ".join(TARGETS), MCNG_SLURM_REMAKE=" ".join(REMAKE))
    # Own session: on a timeout the whole tree gets SIGTERM, so the script's trap still tears
    # SLURM down and Snakemake cancels its jobs.
    process = subprocess.Popen(["bash", str(SCRIPT)], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, env=env,
                               start_new_session=True)
    start = time.monotonic()
    try:
        output, _ = process.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            output, _ = process.communicate(timeout=90)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            output, _ = process.communicate()
        pytest.fail(f"{SCRIPT.name} took more than {TIMEOUT:.0f} s; stopped. Output:\n{output}")
    elapsed = time.monotonic() - start
    if process.returncode != 0:
        pytest.fail(f"{SCRIPT.name} failed (exit {process.returncode}, {elapsed:.0f} s). "
                    f"Output:\n{output}", pytrace=False)
    # The job ids SLURM gave and the timings belong in CI's log even when the test passes.
    with capsys.disabled():
        print("\n" + output)
