"""Mutation testing of the core modules with Cosmic Ray, one module at a time (slow: not in CI).

    python tests/mutation/run_mutation.py list              # the targets and their test files
    python tests/mutation/run_mutation.py run TARGET [...]  # mutate TARGET, run its tests
    python tests/mutation/run_mutation.py run --resume TARGET  # go on with an interrupted run
    python tests/mutation/run_mutation.py run --sample 150 TARGET  # a seeded random sample
    python tests/mutation/run_mutation.py report TARGET     # the counts and the survivors' diffs

Each target is one module with the unit tests that are its own (a per-module subset keeps a run
within minutes) and, for a large module, the functions whose mutants are kept.  The run happens in
a throw-away copy of the repository (tests/workspace.py), because Cosmic Ray rewrites the module
in place for every mutant: an interrupted run then cannot leave a mutant in the developer's tree.
The session database (the mutants and their outcomes) is kept in tests/mutation/sessions/, which
is ignored by git, so that ``report`` can be rerun and the survivors read.

numba: Cosmic Ray mutates the source file, so the ``@njit`` kernels are mutated like any other
code and compiled from the mutated source.  Every test run gets a fresh, empty NUMBA_CACHE_DIR:
numba's on-disk cache is keyed by the source file's timestamp and size, and a mutant that keeps
the size (``<`` to ``>``) written within the timestamp's resolution could otherwise be served
the kernel compiled for another mutant or for the original.  The JIT stays on (no
NUMBA_DISABLE_JIT) because what the tests must judge is the compiled kernel the pipeline runs:
without the JIT an out-of-range index raises IndexError (a kill that numba, which does not check
bounds, would never give), integer arithmetic follows Python's unbounded ints rather than int64,
and the kernels run orders of magnitude slower, so the tests would time out instead of answering.
The price is one compilation per mutant, paid in the timeout.

Sampling: ``--sample K`` runs K of the mutants the filters kept, drawn with a fixed seed from
the mutants sorted by place and operator (so the same source gives the same sample), and marks
the others skipped with the output ``SAMPLED_OUT``.  The score of a uniform sample is an
unbiased estimate of the whole module's; ``report`` gives it with its Wilson interval.  It is
for the modules whose every mutant costs a numba compilation, where the whole set takes hours.
"""

from __future__ import annotations

import argparse
import ast
import os
import sqlite3
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
SAMPLED_OUT = "not in the sample"
SAMPLE_SEED = 0
REPO = HERE.parents[1]
SESSIONS = HERE / "sessions"
sys.path.insert(0, str(REPO / "tests"))

from workspace import make_workspace  # noqa: E402


@dataclass(frozen=True)
class Target:
    module: str
    tests: tuple[str, ...]
    # Only mutants inside these top-level functions or methods (``Class.method``) are run; empty
    # means the whole module.
    functions: tuple[str, ...] = ()


TARGETS: dict[str, Target] = {
    "seedstats": Target(
        "src/mcng/experiment/seedstats.py",
        ("tests/unit/test_seedstats.py", "tests/unit/test_seeding_sources.py",
         "tests/unit/test_interval_coverage.py", "tests/unit/test_power.py"),
    ),
    "verdicts": Target(
        "src/mcng/experiment/verdicts.py",
        ("tests/unit/test_seedstats.py", "tests/unit/test_behaviour.py",
         "tests/unit/test_situations.py"),
    ),
    "multiplicity": Target(
        "src/mcng/experiment/multiplicity.py",
        ("tests/unit/test_multiplicity.py", "tests/unit/test_behaviour.py"),
    ),
    "claims": Target(
        "src/mcng/experiment/claims.py",
        ("tests/unit/test_behaviour.py", "tests/unit/test_onset.py"),
    ),
    "dimension": Target(
        "src/mcng/learning/dimension.py",
        ("tests/unit/test_dimension.py",),
    ),
    # The choice of the scaling region with its saturation limit, which every controlled net's
    # exponent depends on: a run of minutes instead of the whole module's hour.
    "dimension-fit": Target(
        "src/mcng/learning/dimension.py",
        ("tests/unit/test_dimension.py",),
        ("_scaling_region", "_admissible_range"),
    ),
    "robot": Target(
        "src/mcng/world/robot.py",
        ("tests/unit/test_robot.py", "tests/unit/test_env.py", "tests/unit/test_defaults.py"),
    ),
    # The gas module is large; its control rules are what the magnification results rest on.
    "gas-control": Target(
        "src/mcng/learning/gas.py",
        ("tests/unit/test_gas.py",),
        ("_start_estimates", "_local_rate", "_literal_rate", "_capped",
         "information_optimal_exponent", "literal_reference_bracket"),
    ),
    "sensorimotor": Target(
        "src/mcng/learning/sensorimotor.py",
        ("tests/unit/test_sensorimotor.py",),
    ),
}


# Operators left out, so that the score counts mutants that say something about the tests:
# ``|`` in these modules is a type annotation (never evaluated under ``from __future__ import
# annotations``), so its mutants are all equivalent; bitwise and shift operators put into float
# arithmetic, and identity comparisons (``is``) put in place of numeric ones, fail on the first
# call whatever the tests check, and would only pad the score.
EXCLUDED_OPERATORS = (
    r"core/ReplaceBinaryOperator_BitOr_",
    r"core/ReplaceBinaryOperator_\w+_(BitAnd|BitOr|BitXor|LShift|RShift)$",
    r"core/ReplaceComparisonOperator_\w+_(Is|IsNot)$",
)


def function_lines(module: Path, names: tuple[str, ...]) -> list[str]:
    """Line ranges ("first-last") of the named functions, so the filter follows edits."""
    tree = ast.parse(module.read_text())
    found: dict[str, str] = {}
    for node in tree.body:
        candidates = [(node.name, node)] if isinstance(node, ast.FunctionDef) else []
        if isinstance(node, ast.ClassDef):
            candidates = [(f"{node.name}.{item.name}", item) for item in node.body
                          if isinstance(item, ast.FunctionDef)]
        for name, item in candidates:
            if name in names:
                found[name] = f"{item.lineno}-{item.end_lineno}"
    missing = sorted(set(names) - set(found))
    if missing:
        raise SystemExit(f"{module}: no function named {', '.join(missing)}")
    return [found[name] for name in names]


def config_text(target: Target, timeout: float) -> str:
    tests = " ".join(target.tests)
    # TOML literal strings ('...'), so the patterns' backslashes reach the regex unchanged.
    excluded = ", ".join(f"'{pattern}'" for pattern in EXCLUDED_OPERATORS)
    command = f"{sys.executable} {HERE / 'run_mutation.py'} pytest {tests}"
    text = (
        "[cosmic-ray]\n"
        f'module-path = "{target.module}"\n'
        f"timeout = {timeout:.0f}\n"
        "excluded-modules = []\n"
        f'test-command = "{command}"\n\n'
        '[cosmic-ray.distributor]\nname = "local"\n\n'
        "[cosmic-ray.filters.operators-filter]\n"
        f"exclude-operators = [{excluded}]\n"
    )
    if target.functions:
        lines = ", ".join(f'"{span}"' for span in function_lines(REPO / target.module,
                                                                 target.functions))
        text += f'\n[cosmic-ray.filters.line-filter.lines]\n"{target.module}" = [{lines}]\n'
    return text


def fresh_cache_pytest(tests: list[str]) -> int:
    """The test command of every mutant: its tests, stopping at the first failure."""
    with tempfile.TemporaryDirectory(prefix="mcng-mutant-numba-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        return subprocess.run(
            [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests],
            env=env, check=False,
        ).returncode


def _mutation_key(item) -> tuple:
    return tuple((m.start_pos, m.end_pos, m.operator_name, m.occurrence) for m in item.mutations)


def keep_sample(session: Path, size: int) -> None:
    """Mark all but a seeded random ``size`` of the session's pending mutants as sampled out."""
    import numpy as np
    from cosmic_ray.work_db import use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    with use_db(str(session)) as db:
        # Job ids are random per session; the mutation's place and operator are not.
        pending = [item.job_id for item in sorted(db.pending_work_items, key=_mutation_key)]
        if size >= len(pending):
            return
        keep = set(np.random.default_rng(SAMPLE_SEED).choice(pending, size, replace=False))
        db.set_multiple_results([job for job in pending if job not in keep],
                                WorkResult(worker_outcome=WorkerOutcome.SKIPPED,
                                           output=SAMPLED_OUT))


def run(name: str, resume: bool = False, sample: int | None = None) -> None:
    """Mutate one target and run its tests per mutant; ``resume`` runs only the mutants left,
    ``sample`` a seeded random subset of that many."""
    target = TARGETS[name]
    SESSIONS.mkdir(exist_ok=True)
    session = SESSIONS / f"{name}.sqlite"
    resume = resume and session.exists()
    if not resume:
        session.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"mcng-mutation-{name}-") as scratch:
        workspace = make_workspace(Path(scratch))
        env = dict(os.environ, PYTHONPATH=str(workspace / "src"))
        # The unmutated tests must pass; their time (with a cold numba cache) sets the timeout.
        started = time.monotonic()
        if fresh_cache_pytest_in(workspace, env, target) != 0:
            raise SystemExit(f"{name}: the unmutated tests fail; fix them first")
        baseline = time.monotonic() - started
        timeout = max(30.0, 3.0 * baseline)
        config = workspace / "cosmic-ray.toml"
        config.write_text(config_text(target, timeout))

        def cr(tool: str, *args: str) -> None:
            # Cosmic Ray's commands are installed beside the interpreter that runs this script.
            executable = str(Path(sys.executable).parent / tool)
            subprocess.run([executable, *args], cwd=workspace, env=env, check=True)

        if not resume:
            cr("cosmic-ray", "init", str(config), str(session))
            cr("cr-filter-operators", str(session), str(config))
            if target.functions:
                cr("cr-filter-lines", "--config", str(config), str(session))
            if sample is not None:
                keep_sample(session, sample)
        print(f"{name}: baseline {baseline:.1f} s, timeout {timeout:.0f} s", flush=True)
        cr("cosmic-ray", "exec", str(config), str(session))
    report(name)


def fresh_cache_pytest_in(workspace: Path, env: dict[str, str], target: Target) -> int:
    return subprocess.run(
        [sys.executable, str(HERE / "run_mutation.py"), "pytest", *target.tests],
        cwd=workspace, env=env, check=False, stdout=subprocess.DEVNULL,
    ).returncode


def report(name: str) -> None:
    """Counts (killed, survived, timed out, skipped by the filter) and each survivor's diff."""
    session = SESSIONS / f"{name}.sqlite"
    if not session.exists():
        raise SystemExit(f"{name}: no session {session}; run it first")
    with sqlite3.connect(session) as db:
        rows = db.execute(
            "SELECT LOWER(r.worker_outcome), LOWER(r.test_outcome), r.output, r.diff, m.job_id, "
            "m.operator_name, m.start_pos_row FROM work_results r "
            "JOIN mutation_specs m ON m.job_id = r.job_id ORDER BY m.start_pos_row"
        ).fetchall()
        pending = db.execute(
            "SELECT COUNT(*) FROM mutation_specs WHERE job_id NOT IN "
            "(SELECT job_id FROM work_results)"
        ).fetchone()[0]
    sampled_out = sum(1 for row in rows if row[0] == "skipped" and row[2] == SAMPLED_OUT)
    run_rows = [row for row in rows if row[0] != "skipped"]
    timed_out = [row for row in run_rows if row[1] == "killed" and row[2] == "timeout"]
    killed = [row for row in run_rows if row[1] == "killed" and row[2] != "timeout"]
    survived = [row for row in run_rows if row[1] == "survived"]
    other = [row for row in run_rows if row[1] not in ("killed", "survived")]
    done = len(run_rows)
    score = 100.0 * (len(killed) + len(timed_out)) / done if done else float("nan")
    print(f"{name}: {done} mutants run, {len(killed)} killed, {len(survived)} survived, "
          f"{len(timed_out)} timed out, {len(other)} incompetent, {pending} not run; "
          f"score {score:.1f} %")
    if sampled_out:
        from mcng.experiment.seedstats import wilson_interval

        low, high = wilson_interval(len(killed) + len(timed_out), done)
        print(f"{name}: a random sample of {done + pending} of the {done + pending + sampled_out} "
              f"mutants the filters kept; 95 % interval of the module's score "
              f"{100 * low:.1f}-{100 * high:.1f} %")
    for row in survived:
        print(f"\n--- survivor {row[4]} ({row[5]}, line {row[6]})\n{row[3]}")


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list")
    for command in ("run", "report"):
        parser_of = sub.add_parser(command)
        parser_of.add_argument("targets", nargs="+", choices=sorted(TARGETS))
        if command == "run":
            parser_of.add_argument("--resume", action="store_true",
                                   help="keep the session and run only its mutants not yet run")
            parser_of.add_argument("--sample", type=int, metavar="K",
                                   help="run a seeded random sample of K mutants")
    sub.add_parser("pytest").add_argument("tests", nargs="+")
    args = parser.parse_args(argv)
    if args.command == "list":
        for name, target in TARGETS.items():
            scope = f" ({', '.join(target.functions)})" if target.functions else ""
            print(f"{name}: {target.module}{scope}\n    {' '.join(target.tests)}")
    elif args.command == "pytest":
        return fresh_cache_pytest(args.tests)
    else:
        for name in args.targets:
            if args.command == "run":
                run(name, args.resume, args.sample)
            else:
                report(name)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
