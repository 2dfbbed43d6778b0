"""What a stage's log ends with: its process's CPU time, split at the stage's start, and peak."""

import subprocess
import sys

from mcng.pipeline.stagelog import (
    StageResources,
    peak_memory_mb,
    process_cpu_seconds,
    read_resources,
    resources_line,
    stage_log,
)


def test_stage_log_ends_with_what_the_process_used(tmp_path):
    log_path = tmp_path / "stage.log"
    before = process_cpu_seconds()
    with stage_log(log_path):
        started = process_cpu_seconds()
        sum(i * i for i in range(300_000))  # some CPU time
    after = process_cpu_seconds()
    used = read_resources(log_path)
    # The whole process's CPU time, split where the log was opened (to the line's hundredths).
    assert before - 0.01 <= used.startup_s <= started + 0.01
    assert started - 0.01 <= used.cpu_s <= after + 0.01
    assert used.work_s > 0
    assert 0 < used.peak_mb <= peak_memory_mb() + 0.1


def test_read_resources_parses_the_line_it_writes(tmp_path):
    log_path = tmp_path / "stage.log"
    line = resources_line(StageResources(cpu_s=12.3456, startup_s=1.5, peak_mb=300.04))
    log_path.write_text("progress\n" + line)
    assert read_resources(log_path) == StageResources(12.35, 1.5, 300.0)
    assert "of which 1.50 before the stage began" in line and "and 10.85 its work" in line
    log_path.write_text("progress\nstage failed:\nTraceback ...\n")
    assert read_resources(log_path) is None


def test_the_peak_memory_is_this_processs_not_its_parents():
    """A job forked by Snakemake (200 MB) must not report Snakemake's peak: measured in a
    child that execs Python after its parent grew to 300 MB, far beyond what the child uses."""
    code = ("import subprocess, sys\n"
            "ballast = b'x' * (300 * 2**20)\n"  # written, so resident
            "print(subprocess.run([sys.executable, '-c', 'from mcng.pipeline.stagelog import "
            "peak_memory_mb; print(peak_memory_mb())'], capture_output=True, text=True,"
            " check=True).stdout)")
    child_peak = float(subprocess.run([sys.executable, "-c", code], capture_output=True,
                                      text=True, check=True).stdout)
    assert 0 < child_peak < 200
