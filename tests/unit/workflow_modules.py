"""The workflow's own Python modules (workflow/*.py), loaded from their files for the tests:
they are not part of the mcng package, and Snakemake imports them from the workflow folder."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

WORKFLOW = Path(__file__).resolve().parents[2] / "workflow"


def load_workflow_module(name: str) -> ModuleType:
    """A fresh copy of ``workflow/{name}.py``."""
    spec = importlib.util.spec_from_file_location(name, WORKFLOW / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
