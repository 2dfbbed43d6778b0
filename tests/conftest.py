"""Shared test set-up: tests/ is importable, so test modules can share data such as bad_configs."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
