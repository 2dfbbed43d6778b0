"""Our kernels: numba functions that a job runs from a library compiled ahead of time.

Importing numba and making the first call of a process (which loads numba's NumPy registries,
even for a kernel read from numba's on-disk cache) cost a job 1.1-1.3 CPU s here
(2026-12-18), two thirds of the start-up of every job that calls a kernel.  So
:func:`njit` does not hand the function to numba when the module is imported.  It returns a
:class:`Kernel`, which at its first call looks for its compiled form in its *ahead-of-time
library* (:mod:`mcng.common.aot`: the same functions, compiled once per change of their source by
numba's ``pycc`` into ordinary extension modules).  If the library is current and has the
kernel compiled for the types of the call, the call goes there, and numba is never imported.
Otherwise -- no library, a stale one, other argument types, ``MCNG_AOT=0`` or
``NUMBA_DISABLE_JIT=1`` -- it goes to numba's JIT dispatcher, made then, as before.  Both
compile the same function with the same numba and LLVM, without ``fastmath``, so they give
the same bits (``tests/unit/test_aot.py``).

A kernel named in a library is compiled there for the signatures its ``exports`` list (numba's
signature strings).  The library's unboxing of an argument checks only the item size, so a
call reaches it only when every argument has exactly an exported type (:func:`_exact_types`):
the dtype and number of dimensions, C-contiguous, aligned and writable, or a Python or NumPy
scalar of the type.  Anything else goes to the JIT, which compiles a specialisation for it.

A kernel called from another kernel is typed by numba through :attr:`Kernel._numba_type_`:
its dispatcher, as if the module had made it at import.  An :class:`Intrinsic` (an operation
in LLVM's own terms, ``numba.extending.intrinsic``) is made the same way, when numba first
types a kernel that calls it.

Before numba's first use, :func:`load_blas_alone` loads ``scipy.linalg.cython_blas`` under
its own name, without running its package's ``__init__``.  One of numba's registries
(``numba.np.arraymath``) checks at import that BLAS is available by importing that module;
Python imports the parent package first, which would run all of ``scipy.linalg`` and SciPy's
array-API layer (about 0.5 CPU s) although none of our kernels calls BLAS.  Python finds the
full name in ``sys.modules`` from then on, so numba's check and its later look-ups of BLAS
routines get the same module, and a later ``import scipy.linalg`` runs its package normally.
"""

from __future__ import annotations

import functools
import importlib.machinery
import importlib.util
import os
import sys
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

__all__ = ["KERNELS", "Intrinsic", "Kernel", "load_blas_alone", "njit"]

BLAS_MODULE = "scipy.linalg.cython_blas"
_PACKAGE = BLAS_MODULE.rpartition(".")[0]
# The environment variable that keeps every kernel on numba's JIT ("0"), e.g. to compare.
AOT_SWITCH = "MCNG_AOT"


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


# Every kernel defined, in the order of definition.
KERNELS: list[Kernel] = []


def _numba_njit() -> Callable[..., Any]:
    load_blas_alone()
    from numba import njit as numba_njit
    return numba_njit


class Kernel:
    """A function compiled by numba, called from the ahead-of-time library where it can be.

    ``options`` are numba's ``njit`` options; ``exports`` the signatures (numba's strings) the
    ahead-of-time library compiles it for, none for a kernel only other kernels call.
    """

    def __init__(self, py_func: Callable[..., Any], options: dict[str, Any],
                 exports: Sequence[str] = ()) -> None:
        functools.update_wrapper(self, py_func)
        self.py_func = py_func
        self.options = dict(options)
        self.exports = tuple(exports)
        self.name = f"{py_func.__module__}.{py_func.__qualname__}"
        self._dispatcher: Any = None
        self._call: Callable[..., Any] = self._first_call
        # Where the calls went: "library", "jit" or both (reported by mcng.common.aot.usage_line).
        self.used: set[str] = set()
        KERNELS.append(self)

    def __call__(self, *args: Any) -> Any:
        return self._call(*args)

    def __repr__(self) -> str:
        return f"<Kernel {self.name}>"

    @property
    def dispatcher(self) -> Any:
        """numba's JIT dispatcher of the function (importing numba the first time)."""
        if self._dispatcher is None:
            self._dispatcher = _numba_njit()(**self.options)(self.py_func)
        return self._dispatcher

    @property
    def _numba_type_(self) -> Any:
        # numba's typeof reads this: a kernel called from a kernel is typed as its dispatcher.
        return self.dispatcher._numba_type_

    def resolve(self, *example: Any) -> Callable[..., Any]:
        """The function a call with ``example``'s arguments goes to, found once: the library's
        compiled form whose types they have exactly, else numba's dispatcher.

        For a caller that makes many calls whose arguments always have the types of
        ``example`` (arrays of its own, and scalars and arrays it builds the same way at every
        call): the routed call checks every argument at every call, about 6 µs for the
        camera's 22, and the returned function does not. The caller vouches for the types;
        the library checks nothing but item sizes.
        """
        for function, types in self._compiled_forms():
            if _exact_types(example, types):
                self.used.add("library")
                return function
        self.used.add("jit")
        return self.dispatcher

    def _compiled_forms(self) -> list[tuple[Callable[..., Any], tuple[Any, ...]]]:
        from mcng.common import aot  # here, not at import: aot imports this module

        return aot.compiled_forms(self) if aot_allowed() else []

    def _first_call(self, *args: Any) -> Any:
        compiled = self._compiled_forms()
        self._call = _route(self, compiled) if compiled else self._jit_call
        return self._call(*args)

    def _jit_call(self, *args: Any) -> Any:
        self.used.add("jit")
        return self.dispatcher(*args)


def aot_allowed() -> bool:
    """Whether kernels may use the ahead-of-time library (not switched off by the environment)."""
    return (os.environ.get(AOT_SWITCH, "1") != "0"
            and os.environ.get("NUMBA_DISABLE_JIT", "0") in ("", "0"))


def _route(kernel: Kernel, compiled: list[tuple[Callable[..., Any], tuple[Any, ...]]]
           ) -> Callable[..., Any]:
    """A call that goes to the first compiled form whose types the arguments have exactly."""
    def call(*args: Any) -> Any:
        for function, types in compiled:
            if _exact_types(args, types):
                kernel.used.add("library")
                return function(*args)
        return kernel._jit_call(*args)

    return call


# Scalar arguments as numba types them: the Python and NumPy types of each exported type.
_SCALARS: dict[str, tuple[type, ...]] = {
    "float64": (float, np.float64),
    "int64": (int, np.int64),
    "bool": (bool, np.bool_),
}


def argument_checks(types: Sequence[Sequence[Any]]) -> tuple[tuple[Any, ...], ...]:
    """The library's argument types (``("array", dtype, ndim)`` or ``("scalar", name)``, as its
    metadata lists them) in the form :func:`_exact_types` compares fastest."""
    return tuple((np.dtype(spec[1]), int(spec[2])) if spec[0] == "array"
                 else (_SCALARS[spec[1]], None) for spec in types)


def _exact_types(args: tuple[Any, ...], checks: tuple[tuple[Any, ...], ...]) -> bool:
    """Whether ``args`` have exactly the exported types (as numba would type them).

    An array must have the dtype and number of dimensions and be C-contiguous, aligned and
    writable (``flags.carray``); a scalar must be a Python or NumPy scalar of the type.  (A
    dtype's ``name`` is computed in Python and costs microseconds; comparing dtypes does not.)
    """
    if len(args) != len(checks):
        return False
    for arg, (expected, ndim) in zip(args, checks, strict=True):
        if ndim is None:
            if type(arg) not in expected:
                return False
        elif (type(arg) is not np.ndarray or arg.ndim != ndim
              or not (arg.dtype is expected or arg.dtype == expected)
              or not arg.flags.carray):
            return False
    return True


def njit(function: Callable[..., Any] | None = None, *, exports: Sequence[str] = (),
         **options: Any) -> Any:
    """``numba.njit`` as a :class:`Kernel`: ``@njit(cache=True, exports=("void(f8[::1])",))``."""
    def decorate(py_func: Callable[..., Any]) -> Kernel:
        return Kernel(py_func, options, exports)

    return decorate if function is None else decorate(function)


class Intrinsic:
    """An operation kernels call as a numba intrinsic, made when numba first types one of them.

    ``numba.extending.intrinsic`` at import would import numba in every job; ``build`` makes
    the intrinsic (and imports numba) only then, and numba types the calls through
    :attr:`_numba_type_`.  A call from Python, as a kernel makes under ``NUMBA_DISABLE_JIT``,
    goes to ``python``, the same operation.
    """

    def __init__(self, python: Callable[..., Any], build: Callable[[], Any]) -> None:
        functools.update_wrapper(self, python)
        self.python = python
        self._build = build
        self._intrinsic: Any = None

    def __call__(self, *args: Any) -> Any:
        return self.python(*args)

    @property
    def _numba_type_(self) -> Any:
        from numba.core.registry import cpu_target

        typing = cpu_target.typing_context
        if self._intrinsic is None:
            self._intrinsic = self._build()
            # numba registers an intrinsic as it is made; its typing context reads the
            # registry again only when refreshed.
            typing.refresh()
        return typing.resolve_value_type(self._intrinsic)
