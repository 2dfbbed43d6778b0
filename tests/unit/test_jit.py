"""mcng.common.jit: numba starts without scipy.linalg, and BLAS and SciPy still work after it."""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import pytest

from mcng.common import jit


def run_fresh(code: str) -> str:
    """stdout of a fresh interpreter running ``code``."""
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True).stdout.strip()


def test_a_kernel_starts_without_scipy_linalg():
    code = ("import sys\nimport numpy as np\nfrom mcng.common.jit import njit, BLAS_MODULE\n"
            "@njit\ndef twice(x):\n    return 2 * x\n"
            "print(twice(np.arange(3)).tolist(), 'scipy.linalg' in sys.modules,"
            " BLAS_MODULE in sys.modules)")
    assert run_fresh(code) == "[0, 2, 4] False True"


def test_without_the_loader_numba_imports_scipy_linalg():
    """The cost the loader avoids is real: plain numba's first kernel imports scipy.linalg."""
    code = ("import sys\nimport numpy as np\nfrom numba import njit\n"
            "@njit\ndef twice(x):\n    return 2 * x\n"
            "twice(np.arange(3))\nprint('scipy.linalg' in sys.modules)")
    assert run_fresh(code) == "True"


def test_blas_in_a_kernel_and_scipy_linalg_afterwards_still_work():
    """numba's np.dot finds its BLAS routines in the module loaded alone; scipy.linalg and
    scipy.stats, imported later, run their packages normally and share that module."""
    code = ("import numpy as np\nfrom mcng.common.jit import njit, BLAS_MODULE\n"
            "@njit\ndef dot(a, b):\n    return np.dot(a, b)\n"
            "a = np.arange(6.0).reshape(2, 3)\nb = np.arange(3.0)\n"
            "print(dot(a, b).tolist())\n"
            "import scipy.linalg, scipy.stats, sys\n"
            "import scipy.linalg.cython_blas as blas\n"
            "print(scipy.linalg.solve(np.diag([2.0, 4.0]), np.ones(2)).tolist(),"
            " round(float(scipy.stats.norm.cdf(0.0)), 3), blas is sys.modules[BLAS_MODULE])")
    assert run_fresh(code).splitlines() == ["[5.0, 14.0]", "[0.5, 0.25] 0.5 True"]


def test_the_loader_leaves_an_imported_scipy_linalg_alone():
    import scipy.linalg  # noqa: F401  # the usual state of a process that tests

    before = dict(sys.modules)
    assert jit.load_blas_alone() is False
    assert sys.modules == before


@pytest.mark.parametrize("find_spec", [lambda name: None,
                                       lambda name: (_ for _ in ()).throw(ImportError(name))],
                         ids=["not found", "import error"])
def test_without_scipy_the_loader_does_nothing(monkeypatch: pytest.MonkeyPatch, find_spec):
    for name in (jit.BLAS_MODULE, "scipy.linalg"):
        monkeypatch.delitem(sys.modules, name, raising=False)
    monkeypatch.setattr(importlib.util, "find_spec", find_spec)
    assert jit.load_blas_alone() is False
    assert jit.BLAS_MODULE not in sys.modules
