"""The small pipeline through a real single-node SLURM gives the local run's tables.

All the work is in run_slurm_test.sh (bash: it brings SLURM up and down as root); this only
collects its run, so that the README's test command covers it.  The run starts from the
session's local run of the small config (the workflow tests' ``small_run``), which it copies
and compares with instead of making a second one, in the background as soon as that run exists
(tests/slurm_run.py, tests/conftest.py); this test is ordered last and waits for it.
It needs root and apt-get (slurm_up.sh installs and starts SLURM), so without them it is
skipped; MCNG_SKIP_SLURM=1 skips it on purpose.
"""

from __future__ import annotations

import pytest
from slurm_run import SCRIPT, TIMEOUT, skip_reason

pytestmark = pytest.mark.slurm


@pytest.mark.skipif(skip_reason() is not None, reason=f"SLURM test skipped: {skip_reason()}")
def test_small_pipeline_through_slurm_gives_the_local_tables(slurm_run, capsys):
    finished = slurm_run.wait(TIMEOUT)
    if finished.returncode is None:
        pytest.fail(f"{SCRIPT.name} took more than {TIMEOUT:.0f} s; stopped. Output:\n"
                    f"{finished.output}")
    if finished.returncode != 0:
        pytest.fail(f"{SCRIPT.name} failed (exit {finished.returncode}, "
                    f"{finished.elapsed:.0f} s). Output:\n{finished.output}", pytrace=False)
    # The job ids SLURM gave and the timings belong in CI's log even when the test passes.
    with capsys.disabled():
        print(f"\n{SCRIPT.name}: {finished.elapsed:.0f} s from its start, beside the other "
              f"tests\n{finished.output}")
