"""The SLURM test's run (tests/slurm/run_slurm_test.sh), started beside the other tests.

The script brings up a single-node SLURM (as root, with apt-get), remakes one seed's results
and the tables that read them through it in a copy of the session's finished small run, and
compares every file it wrote with that run's.  Its run mostly waits -- sbatch, the plugin's
status checks, two Snakemake starts per job -- so the session starts it in the background as
soon as the small run exists (tests/conftest.py), and the workflow tests' computing fills its
waits; the SLURM test, run last, collects it.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from background import BackgroundCommand

SCRIPT = Path(__file__).resolve().parent / "slurm" / "run_slurm_test.sh"
# What goes through SLURM: one seed's results, remade in a copy of the finished small run from
# which they are removed, and the tables that read them -- every kind of job: per seed
# (collect, dimension, and for all nets train_gas, train_sensorimotor and trials) and across
# seeds (the two table stages).  Each SLURM job starts Snakemake twice (sbatch, then srun),
# seconds of overhead for every one: the second seed, the figures, the theory check and the
# report would only add jobs of kinds already covered.  The script alone
# (`bash tests/slurm/run_slurm_test.sh`) runs the whole
# pipeline in a fresh workspace.
TARGETS = ["reports/tables/entropy.csv", "reports/tables/behaviour.csv"]
REMAKE = ["data/raw/seed0", "data/interim/seed0", "data/processed/seed0"]
# A few minutes from its start beside the workflow tests; a hung run must not hold CI for ever.
TIMEOUT = float(os.environ.get("MCNG_SLURM_TEST_TIMEOUT", "720"))


def skip_reason() -> str | None:
    """Why the SLURM test cannot run here, or None."""
    if os.environ.get("MCNG_SKIP_SLURM") == "1":
        return "MCNG_SKIP_SLURM=1"
    if os.geteuid() != 0:
        return "needs root: tests/slurm/slurm_up.sh installs and starts SLURM and munge"
    if shutil.which("apt-get") is None:
        return "needs apt-get: tests/slurm/slurm_up.sh installs slurm-wlm and munge with it"
    return None


def start_slurm_run(reference: Path) -> BackgroundCommand:
    """The script on ``reference`` (a finished small run, left as it is), in the background."""
    env = dict(os.environ, PYTHON=sys.executable, MCNG_SLURM_REFERENCE=str(reference),
               MCNG_SLURM_TARGETS=" ".join(TARGETS), MCNG_SLURM_REMAKE=" ".join(REMAKE))
    return BackgroundCommand(["bash", str(SCRIPT)], env)
