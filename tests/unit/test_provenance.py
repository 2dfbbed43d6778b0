"""The jobs' cost in the report: wall time from the benchmark files, CPU and memory from logs."""

import math

from mcng.pipeline.provenance import benchmark_frame
from mcng.pipeline.stagelog import StageResources, resources_line


def _benchmark(path, seconds, sampled_rss):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"s\tmax_rss\tcpu_time\n{seconds}\t{sampled_rss}\t0.5\n")


def test_a_jobs_cpu_time_and_peak_come_from_its_log_and_its_wall_time_from_the_benchmark(
        tmp_path):
    logs = tmp_path / "logs"
    _benchmark(logs / "benchmarks/collect/seed0.tsv", 3.25, 80.0)
    (logs / "collect").mkdir()
    (logs / "collect/seed0.log").write_text(
        "progress\n" + resources_line(StageResources(cpu_s=2.75, startup_s=1.0, peak_mb=190.5)))
    # A log from before the account existed, and a benchmark without a log at all.
    _benchmark(logs / "benchmarks/claims.tsv", 1.5, 60.0)
    (logs / "claims.log").write_text("wrote the claims\n")
    _benchmark(logs / "benchmarks/sensitivity/depth1/trials/seed0.tsv", 9.0, 70.0)

    frame = benchmark_frame(logs / "benchmarks").set_index("job")

    assert list(frame.index) == ["claims", "collect/seed0", "sensitivity/depth1/trials/seed0"]
    collect = frame.loc["collect/seed0"]
    assert (collect.seconds, collect.cpu_seconds, collect.max_rss_mb) == (3.25, 2.75, 190.5)
    for job in ("claims", "sensitivity/depth1/trials/seed0"):
        assert math.isnan(frame.loc[job, "cpu_seconds"])
    # Without the account the benchmark's sampled peak is what there is.
    assert frame.loc["claims", "max_rss_mb"] == 60.0
