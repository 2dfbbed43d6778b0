"""The compiler of our kernels: numba's ``njit``, without SciPy's linear algebra at start-up.

numba loads its NumPy registries in the first compile, or the first load from its cache, of
a process.  One of them (``numba.np.arraymath``) checks at import that BLAS is available by
importing ``scipy.linalg.cython_blas``.  Python imports a module's parent package first, so
that line runs ``scipy/linalg/__init__.py``: all of ``scipy.linalg`` and SciPy's array-API
layer, about 0.5 CPU s here (2026-12-18).  That was a third of the start-up of every job that
calls a kernel, although none of our kernels calls BLAS.

So before numba's first use, :func:`load_blas_alone` loads that one extension module under
its own name, without running its package's ``__init__``.  Python finds the full name in
``sys.modules`` from then on, so numba's check and its later look-ups of BLAS routines, by
that name, get the same module.  A later ``import scipy.linalg`` runs its package normally.
Every module of ours that defines a kernel imports ``njit`` from here.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys

from numba import njit

__all__ = ["load_blas_alone", "njit"]

BLAS_MODULE = "scipy.linalg.cython_blas"
_PACKAGE = BLAS_MODULE.rpartition(".")[0]


def load_blas_alone() -> bool:
    """Load ``scipy.linalg.cython_blas`` without ``scipy.linalg``; whether it was loaded now.

    Does nothing if either is imported already, or if SciPy or the module cannot be found
    (numba's own check then reports what is missing, as it would have).
    """
    if BLAS_MODULE in sys.modules or _PACKAGE in sys.modules:
        return False
    try:
        package = importlib.util.find_spec(_PACKAGE)  # imports scipy, not scipy.linalg
    except ImportError:
        return False
    if package is None or package.submodule_search_locations is None:
        return False
    spec = importlib.machinery.PathFinder.find_spec(BLAS_MODULE,
                                                    package.submodule_search_locations)
    if spec is None or spec.loader is None:
        return False
    module = importlib.util.module_from_spec(spec)
    sys.modules[BLAS_MODULE] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[BLAS_MODULE]
        raise
    return True


load_blas_alone()
