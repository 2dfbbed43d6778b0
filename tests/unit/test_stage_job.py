"""workflow/stage_job.py: a stage's script gets the job Snakemake planned, without Snakemake."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from workflow_modules import load_workflow_module

WORKFLOW = Path(__file__).resolve().parents[2] / "workflow"
RUNNER = WORKFLOW / "stage_job.py"

# A script that writes what it sees of its job, and whether Snakemake was imported.
SEEN = '''
import json, sys
job = snakemake
seen = {"input": list(job.input), "walk": job.input.walk, "gases": job.input.gases,
        "none": job.input.none, "get_none": job.input.get("none"),
        "get_missing": job.input.get("missing", "default"), "keys": job.input.keys(),
        "output": job.output[0], "log": job.log[0], "params": vars(job.params),
        "seed": job.wildcards.seed, "scriptdir": job.scriptdir, "name": __name__,
        "snakemake_imported": any(m.split(".")[0] == "snakemake" for m in sys.modules)}
open(job.output[0], "w").write(json.dumps(seen))
'''

SNAKEFILE = '''
import sys
sys.path.insert(0, {workflow!r})
from stage_job import job_param

PARAMS = {{"settings": {{"b": [1, 2.5], "a": {{"z": None, "y": True}}}}, "depth": 5,
          "seed_twice": lambda wildcards: 2 * int(wildcards.seed)}}

rule all:
    input: "out/seen_7.json"

rule make:
    output: "in/{{name}}.txt"
    shell: "echo {{wildcards.name}} > {{output}}"

rule seen:
    input:
        walk="in/walk.txt",
        gases=["in/g1.txt", "in/g2.txt"],
        none=[],
    output: "out/seen_{{seed}}.json"
    params: **PARAMS, job=job_param(PARAMS)
    log: "logs/seen_{{seed}}.log"
    shell: '{python} {runner} {script} {{params.job:q}} {{log:q}}'
'''


def load_module():
    return load_workflow_module("stage_job")


def test_a_script_sees_its_job_as_snakemake_planned_it_and_snakemake_is_not_imported(tmp_path):
    script = tmp_path / "seen.py"
    script.write_text(SEEN, encoding="utf-8")
    (tmp_path / "Snakefile").write_text(SNAKEFILE.format(
        workflow=str(WORKFLOW), python=sys.executable, runner=RUNNER, script=script),
        encoding="utf-8")
    subprocess.run([sys.executable, "-m", "snakemake", "-j1", "-q"], cwd=tmp_path, check=True,
                   capture_output=True)
    seen = json.loads((tmp_path / "out" / "seen_7.json").read_text(encoding="utf-8"))
    assert seen == {
        "input": ["in/walk.txt", "in/g1.txt", "in/g2.txt"], "walk": "in/walk.txt",
        "gases": ["in/g1.txt", "in/g2.txt"], "none": [], "get_none": [],
        "get_missing": "default", "keys": ["walk", "gases", "none"],
        "output": "out/seen_7.json", "log": "logs/seen_7.log",
        "params": {"settings": {"b": [1, 2.5], "a": {"z": None, "y": True}}, "depth": 5,
                   "seed_twice": 14},
        "seed": "7", "scriptdir": str(script.parent.resolve()), "name": "__main__",
        "snakemake_imported": False}
    # The description keeps the params' order (a script may iterate a mapping in it).
    (description,) = (tmp_path / ".snakemake" / "mcng-jobs").glob("*.json")
    params = json.loads(description.read_text(encoding="utf-8"))["params"]
    assert list(params) == ["settings", "depth", "seed_twice"]
    assert list(params["settings"]) == ["b", "a"]


class Named(list):
    """Snakemake's named list as describe() reads it: the paths, and (name, value) items."""

    def __init__(self, paths, names):
        super().__init__(paths)
        self.names = names

    def items(self):
        return list(self.names.items())


def test_a_description_is_written_once_under_its_content(tmp_path):
    module = load_module()
    description = module.describe(Named(["a", "b"], {"walk": "a"}), Named(["c"], {}),
                                  {"depth": 3}, {"seed": 1})
    assert description["wildcards"] == {"seed": "1"}
    path = Path(module.write_description(description, tmp_path))
    stamp = path.stat().st_mtime_ns
    os.utime(path, ns=(stamp - 10**9, stamp - 10**9))
    assert module.write_description(description, tmp_path) == str(path)
    assert path.stat().st_mtime_ns == stamp - 10**9  # found, not written again
    other = module.write_description({**description, "params": {"depth": 4}}, tmp_path)
    assert other != str(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([path.name, Path(other).name])
    assert json.loads(path.read_text(encoding="utf-8")) == description


@pytest.mark.parametrize("params, named_in_message", [
    ({"pose": (0.1, 0.2)}, "pose"),
    ({"by_seed": {0: "a"}}, "by_seed"),
])
def test_params_json_would_change_are_refused(tmp_path, params, named_in_message):
    module = load_module()
    description = module.describe(Named([], {}), Named([], {}), params, {})
    with pytest.raises(ValueError, match=named_in_message):
        module.write_description(description, tmp_path)
    assert not list(tmp_path.iterdir())


def test_params_json_cannot_hold_are_refused(tmp_path):
    module = load_module()
    description = module.describe(Named([], {}), Named([], {}), {"path": Path("x")}, {})
    with pytest.raises(ValueError, match="params"):
        module.write_description(description, tmp_path)


def test_an_unknown_stage_is_named(tmp_path):
    job = tmp_path / "job.json"
    job.write_text("{}", encoding="utf-8")
    finished = subprocess.run([sys.executable, str(RUNNER), "no_such_stage", str(job), "x.log"],
                              capture_output=True, text=True)
    assert finished.returncode != 0
    assert "no_such_stage" in finished.stderr


def test_every_stage_rule_runs_through_the_runner():
    """No rule is left on Snakemake's script: directive (each would pay its preamble)."""
    rules = "\n".join(path.read_text(encoding="utf-8")
                      for path in sorted((WORKFLOW / "rules").glob("*.smk")))
    assert "\n    script:" not in rules
    stages = {path.stem for path in (WORKFLOW / "scripts").glob("*.py")}
    run = {line.split('"')[1] for line in rules.splitlines()
           if line.strip().startswith('stage_command("')}
    assert run == stages
