"""Run a stage's script as Snakemake's ``script:`` directive would, without importing Snakemake.

    python workflow/stage_job.py STAGE JOB LOG...

(STAGE: a stage's name, for ``workflow/scripts/STAGE.py``, or a script's path.)

A ``script:`` job starts with Snakemake's preamble, which imports Snakemake to unpickle the
job's ``snakemake`` object: a do-nothing script job took 0.20-0.30 CPU s here, the same script
run by ``shell:`` 0.03; with NumPy and PyYAML imported, as every stage does, the median start
was 0.40 CPU s against 0.30 through this file (2026-12-18): 0.1 s a job, about 50 CPU s of the
sensitivity run's 509 jobs.  A stage reads only its files, params and wildcards, so the rules
run their scripts (``workflow/scripts/STAGE.py``) through ``shell:`` and this file instead
(``stage_command`` and ``with_job`` in ``rules/common.smk``).

``JOB`` is a file with that part of the job as JSON (:func:`describe`), written when Snakemake
plans the job (:func:`write_description`) and named by its content, so it never changes once
written and a cluster job's Snakemake, planning the same job again, finds the same file.  The
script finds it as the global ``snakemake``, with the attributes and list behaviour of
Snakemake's (``snakemake.input.walk``, ``snakemake.output[0]``, ``snakemake.log[0]``,
``snakemake.params.settings``, ``snakemake.wildcards.seed``, ``snakemake.scriptdir``).

Only the standard library is imported here: this is every job's start.
"""

from __future__ import annotations

import hashlib
import json
import os
import runpy
import sys
import tempfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from types import SimpleNamespace
from typing import Any

WORKFLOW = Path(__file__).resolve().parent
# The library next to this workflow, as the Snakefile's process uses (rules/common.smk).
LIBRARY = WORKFLOW.parent / "src"
# Where the jobs' descriptions go, in the working directory: beside Snakemake's own state.
JOBS = Path(".snakemake") / "mcng-jobs"


class NamedFiles(list):
    """Paths as a list, each name an attribute: one path, or a list of them (as Snakemake's
    named lists: ``input.gases`` is the list of the gases, ``input`` all paths in order)."""

    def __init__(self, items: Iterable[str], names: Mapping[str, str | list[str]]) -> None:
        super().__init__(items)
        self._names = dict(names)
        for name, value in self._names.items():
            setattr(self, name, value)

    def get(self, name: str, default: Any = None) -> Any:
        """The path or paths of ``name``, else ``default`` (as Snakemake's ``Namedlist.get``)."""
        return self._names.get(name, default)

    def keys(self) -> list[str]:
        """The names, in order."""
        return list(self._names)


def files_of(paths: Iterable[Any], named: Iterable[tuple[str, Any]]) -> dict[str, Any]:
    """Every path in order, and each name's path or list of paths."""
    return {"all": [str(path) for path in paths],
            "named": {name: str(value) if isinstance(value, str) else [str(v) for v in value]
                      for name, value in named}}


def describe(input: Any, output: Any, params: Mapping[str, Any],
             wildcards: Mapping[str, str]) -> dict[str, Any]:
    """What a stage's script reads of its job; ``input`` and ``output`` are Snakemake's named
    lists (anything iterable with ``items()``)."""
    return {"input": files_of(input, input.items()), "output": files_of(output, output.items()),
            "params": dict(params), "wildcards": {name: str(value)
                                                  for name, value in wildcards.items()}}


def write_description(description: Mapping[str, Any], directory: Path = JOBS) -> str:
    """Write a job's description as ``directory/<digest>.json`` (atomically, unless a file of
    that content is there already) and return its path.

    Raises ValueError if a param would not read back as it is (a tuple, a key that is not a
    string, a value JSON cannot hold): the script must see the params Snakemake has.
    """
    try:
        text = json.dumps(description)
    except TypeError as error:
        raise ValueError(f"params: {error}") from None
    if json.loads(text)["params"] != description["params"]:
        raise ValueError(f"params {sorted(description['params'])}: not all plain JSON values "
                         "(a tuple, or a key that is not a string)")
    path = directory / f"{hashlib.sha256(text.encode()).hexdigest()[:20]}.json"
    if not path.exists():
        directory.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                handle.write(text)
            os.replace(tmp, path)
        finally:
            Path(tmp).unlink(missing_ok=True)
    return str(path)


def job_param(params: Mapping[str, Any]) -> Callable[[Any, Any, Any], str]:
    """A rule's param ``job``: a function of the job's wildcards, input and output (as
    Snakemake calls it when it plans the job) that writes the job's description and returns its
    path; ``params`` are the rule's other params, values or functions of the wildcards."""
    def job(wildcards: Any, input: Any, output: Any) -> str:
        values = {name: value(wildcards) if callable(value) else value
                  for name, value in params.items()}
        return write_description(describe(input, output, values, wildcards))

    return job


def job_object(description: Mapping[str, Any], log: list[str], script: Path) -> SimpleNamespace:
    """The ``snakemake`` object a stage's script reads, from the job's description."""
    return SimpleNamespace(
        input=NamedFiles(description["input"]["all"], description["input"]["named"]),
        output=NamedFiles(description["output"]["all"], description["output"]["named"]),
        params=SimpleNamespace(**description["params"]),
        wildcards=SimpleNamespace(**description["wildcards"]),
        log=NamedFiles(log, {}),
        scriptdir=str(script.parent))


def script_path(stage: str) -> Path:
    """The script of a stage: ``workflow/scripts/STAGE.py``, or ``stage`` if it is a path."""
    path = Path(stage) if stage.endswith(".py") else WORKFLOW / "scripts" / f"{stage}.py"
    if not path.is_file():
        sys.exit(f"{Path(__file__).name}: no script for stage {stage!r} ({path})")
    return path


def main(argv: list[str]) -> None:
    if len(argv) < 3:
        sys.exit(f"usage: {Path(argv[0]).name} STAGE JOB LOG...")
    stage, job, *log = argv[1:]
    script = script_path(stage).resolve()
    description = json.loads(Path(job).read_text(encoding="utf-8"))
    if str(LIBRARY) not in sys.path:
        sys.path.insert(0, str(LIBRARY))
    sys.argv = [str(script)]
    runpy.run_path(str(script), init_globals={"snakemake": job_object(description, log, script)},
                   run_name="__main__")


if __name__ == "__main__":
    main(sys.argv)
