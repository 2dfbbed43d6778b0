"""Every figure is built one way: a ``matplotlib.figure.Figure`` with a constrained layout, and
no pyplot (whose global state a library should not touch)."""

import re
from pathlib import Path

import pytest

FIGURES = sorted((Path(__file__).resolve().parents[2] / "src/mcng/report/figures").glob("*.py"))


@pytest.mark.parametrize("path", FIGURES, ids=[p.name for p in FIGURES])
def test_figures_use_a_constrained_figure_and_no_pyplot(path):
    source = path.read_text(encoding="utf-8")
    assert "pyplot" not in source
    for call in re.findall(r"\bFigure\((.*?)\)\n", source, flags=re.S):
        assert 'layout="constrained"' in call, call
