"""mcng.common.yaml_files: libyaml's parser gives what PyYAML's own safe loader gives."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
import yaml

from mcng.common.yaml_files import SafeLoader, load_yaml

REPO = Path(__file__).resolve().parents[2]
YAML_FILES = subprocess.run(["git", "ls-files", "*.yaml", "*.yml"], cwd=REPO, check=True,
                            capture_output=True, text=True).stdout.split()


def test_the_c_parser_is_used_where_pyyaml_has_it():
    assert SafeLoader is (yaml.CSafeLoader if yaml.__with_libyaml__ else yaml.SafeLoader)


@pytest.mark.parametrize("name", YAML_FILES)
def test_every_yaml_file_of_the_repository_loads_as_with_the_python_loader(name: str):
    text = (REPO / name).read_text(encoding="utf-8")
    assert load_yaml(text) == yaml.safe_load(text)
    with open(REPO / name, encoding="utf-8") as handle:
        assert load_yaml(handle) == yaml.safe_load(text)


@pytest.mark.parametrize("text", ["on: yes\noff: no\nn: ~\nx: 1e3\ny: 0o17\nz: 2026-12-18\n",
                                  "a: &anchor [1, 2.5, '3']\nb: *anchor\n"],
                         ids=["YAML 1.1 scalars", "anchors"])
def test_scalars_resolve_as_with_the_python_loader(text: str):
    assert load_yaml(text) == yaml.safe_load(text)


def test_a_syntax_error_is_a_yaml_error_that_names_the_line():
    with pytest.raises(yaml.YAMLError, match="line 2"):
        load_yaml("seeds: [0, 1\nrobot: {")


def test_only_safe_tags_are_constructed():
    with pytest.raises(yaml.YAMLError):
        load_yaml("!!python/object/apply:os.system ['true']")
