"""The ahead-of-time library of our kernels: numba's ``pycc``, once per change of their source.

:func:`ensure_library` compiles every kernel that names ``exports`` (see :mod:`mcng.jit`) into
one extension module, ``mcng_kernels_<key>``, with numba's ``pycc``.  The workflow calls it
once before a run's first job (``onstart`` in ``workflow/rules/common.smk``), so the jobs load
the library in a millisecond instead of importing numba and loading its registries; the
command ``python -m mcng.aot`` does the same by hand.  Building takes 15-25 CPU s here
(2026-12-18) and needs a C compiler; without one the kernels simply stay on numba's JIT.

The *key* names what the library was compiled from: the source files of the kernel modules
(:data:`KERNEL_MODULES`; a test checks that their kernels read nothing from elsewhere), the
numba version, the Python ABI and the CPU.  Like numba's own cache, the library is compiled for
the CPU it is built on (``target_cpu = "host"``, the JIT's choice too), so the key includes the
CPU's model and feature flags; a machine that differs (a cluster node of another kind) finds no
library for its key and uses the JIT.  A library whose key does not match is never loaded, so
an edited kernel never runs stale code: until the library is built again, its calls go to the
JIT.

The library and its metadata (``.json``: per kernel, the exported names and argument types)
live beside numba's cache: in ``$NUMBA_CACHE_DIR/mcng_aot`` if that is set, else in
``src/mcng/__pycache__/aot``.  The metadata is written last, atomically, and marks the library
complete; a lock keeps two concurrent builds apart.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib
import importlib.machinery
import importlib.util
import json
import os
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any, TextIO

from mcng.jit import AOT_SWITCH, KERNELS, Kernel, aot_allowed, argument_checks

# The modules that define kernels: what the library is compiled from.
KERNEL_MODULES = ("mcng.normal_quantile", "mcng.raycast", "mcng.camera", "mcng.gas",
                  "mcng.sensorimotor")
LIBRARY_STEM = "mcng_kernels"
_PACKAGE_DIR = Path(__file__).resolve().parent
# Options an exported kernel may have: pycc compiles with numba's defaults (no fastmath).
_EXPORTABLE_OPTIONS = {"cache": (True, False), "fastmath": (False,)}


def library_dir() -> Path:
    """Where the library is kept: beside numba's cache."""
    cache = os.environ.get("NUMBA_CACHE_DIR")
    return Path(cache) / "mcng_aot" if cache else _PACKAGE_DIR / "__pycache__" / "aot"


def _cpu() -> tuple[str, str | None]:
    """The CPU as the key names it, and the target ``pycc`` compiles for.

    On Linux, ``/proc/cpuinfo``'s model and feature flags, and the host's own CPU as the target
    (numba's JIT compiles for the host too).  Elsewhere pycc's generic target, which runs on
    any CPU of the architecture.
    """
    with contextlib.suppress(OSError):
        model, features = "", ""
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8",
                                                    errors="replace").splitlines():
            name, _, value = line.partition(":")
            name = name.strip()
            if name in ("model name", "CPU part", "cpu model") and not model:
                model = value.strip()
            elif name in ("flags", "Features") and not features:
                features = " ".join(sorted(value.split()))
            if model and features:
                break
        if features:
            return f"{os.uname().machine} {model} [{features}]", "host"
    return f"{os.uname().machine} generic", None


def _source_files() -> list[Path]:
    return [_PACKAGE_DIR / f"{name.rpartition('.')[2]}.py" for name in KERNEL_MODULES]


def library_key() -> str:
    """The key of the library the current source, numba, Python and CPU call for."""
    digest = hashlib.sha256()
    for path in _source_files():
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    for part in (*_compiler_versions(), importlib.machinery.EXTENSION_SUFFIXES[0], _cpu()[0]):
        digest.update(part.encode() + b"\0")
    return digest.hexdigest()[:16]


def _compiler_versions() -> list[str]:
    """numba's and llvmlite's version files, read without importing either (or
    ``importlib.metadata``, which would cost a job 70 ms)."""
    versions = []
    for package in ("numba", "llvmlite"):
        spec = importlib.util.find_spec(package)
        if spec is None or spec.origin is None:
            raise ImportError(f"{package} is not installed")
        versions.append((Path(spec.origin).parent / "_version.py").read_text(encoding="utf-8"))
    return versions


@dataclass(frozen=True)
class LibraryPaths:
    """The library's extension module and its metadata, for one key."""

    key: str
    directory: Path

    @property
    def module_name(self) -> str:
        return f"{LIBRARY_STEM}_{self.key}"

    @property
    def module(self) -> Path:
        return self.directory / (self.module_name + importlib.machinery.EXTENSION_SUFFIXES[0])

    @property
    def metadata(self) -> Path:
        return self.directory / f"{self.module_name}.json"


def current_paths() -> LibraryPaths:
    """Where the library for the current key is (or would be)."""
    return LibraryPaths(library_key(), library_dir())


@dataclass
class _Loaded:
    module: ModuleType | None
    kernels: dict[str, list[dict[str, Any]]]
    status: str


@functools.cache
def _loaded() -> _Loaded:
    """This process's library, loaded once; ``module`` None (and why) if there is none."""
    try:
        paths = current_paths()
    except (OSError, ImportError) as error:
        return _Loaded(None, {}, f"no library key ({error})")
    try:
        metadata = json.loads(paths.metadata.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return _Loaded(None, {}, f"no ahead-of-time library for this source and machine "
                                 f"({paths.metadata.name} not in {paths.directory})")
    spec = importlib.util.spec_from_file_location(paths.module_name, paths.module)
    if spec is None or spec.loader is None or metadata.get("key") != paths.key:
        return _Loaded(None, {}, f"{paths.metadata} does not describe {paths.module.name}")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return _Loaded(module, metadata["kernels"], f"ahead-of-time library {paths.module}")


def compiled_forms(kernel: Kernel) -> list[tuple[Callable[..., Any], tuple[Any, ...]]]:
    """The library's functions for ``kernel``, each with its argument types; [] if none."""
    loaded = _loaded()
    if loaded.module is None:
        return []
    return [(getattr(loaded.module, entry["export"]), argument_checks(entry["types"]))
            for entry in loaded.kernels.get(kernel.name, [])]


def jit_reason() -> str:
    """Why a kernel without a library call goes to the JIT: switched off, or no library."""
    if os.environ.get(AOT_SWITCH, "1") == "0":
        return f"the ahead-of-time library is switched off: {AOT_SWITCH}=0"
    if not aot_allowed():
        return "NUMBA_DISABLE_JIT is set: the kernels run as Python"
    return _loaded().status


def usage_line() -> str:
    """Where this process's kernel calls went, for a stage's log; "" if it called none."""
    library = sorted(k.name for k in KERNELS if "library" in k.used)
    jit = sorted(k.name for k in KERNELS if "jit" in k.used)
    if not library and not jit:
        return ""
    parts = []
    if library:
        parts.append(f"{len(library)} from the {_loaded().status}")
    if jit:
        reason = "" if library else f" ({jit_reason()})"
        parts.append(f"{len(jit)} through numba's JIT{reason}: {', '.join(jit)}")
    return f"kernels: {'; '.join(parts)}\n"


# --- building ------------------------------------------------------------------------------


def argument_types(signature: str, kernel: str) -> list[tuple[Any, ...]]:
    """The argument types of an exported signature, as the metadata lists them.

    Only C-contiguous arrays and float64, int64 and boolean scalars can be exported; anything
    else is refused with the kernel's name.
    """
    from numba import types
    from numba.core import sigutils

    args, _ = sigutils.normalize_signature(signature)
    out: list[tuple[Any, ...]] = []
    for position, arg in enumerate(args):
        if isinstance(arg, types.Array) and arg.layout == "C" and arg.mutable:
            out.append(("array", str(arg.dtype), arg.ndim))
        elif arg in (types.float64, types.int64, types.boolean):
            out.append(("scalar", {types.float64: "float64", types.int64: "int64",
                                   types.boolean: "bool"}[arg]))
        else:
            raise ValueError(f"{kernel}: export {signature!r}: argument {position} is {arg}; "
                             "only C-contiguous arrays and float64, int64 or boolean scalars "
                             "can be exported")
    return out


def exported_kernels() -> list[Kernel]:
    """Every kernel of :data:`KERNEL_MODULES` that names signatures to export."""
    for name in KERNEL_MODULES:
        importlib.import_module(name)
    kernels = [k for k in KERNELS if k.exports and k.py_func.__module__ in KERNEL_MODULES]
    for kernel in kernels:
        for option, value in kernel.options.items():
            if value not in _EXPORTABLE_OPTIONS.get(option, ()):
                raise ValueError(f"{kernel.name}: option {option}={value!r} cannot be exported "
                                 "(pycc compiles with numba's defaults)")
    return kernels


@contextlib.contextmanager
def _build_lock(directory: Path) -> Iterator[None]:
    import fcntl

    with open(directory / "build.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def build_library(paths: LibraryPaths) -> dict[str, Any]:
    """Compile the exported kernels into ``paths.module``, then write ``paths.metadata``."""
    import tempfile
    import warnings

    import numba
    from numba.core.errors import NumbaPendingDeprecationWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumbaPendingDeprecationWarning)
        from numba.pycc import CC

    entries: dict[str, list[dict[str, Any]]] = {}
    with tempfile.TemporaryDirectory(dir=paths.directory, prefix=".build-") as scratch:
        compiler = CC(paths.module_name)
        compiler.output_dir = scratch
        compiler.verbose = False
        target = _cpu()[1]
        if target is not None:
            compiler.target_cpu = target
        for kernel in exported_kernels():
            for signature in kernel.exports:
                export = f"k{sum(len(e) for e in entries.values())}"
                types = argument_types(signature, kernel.name)
                compiler.export(export, signature)(kernel.py_func)
                entries.setdefault(kernel.name, []).append(
                    {"export": export, "signature": signature, "types": types})
        compiler.compile()
        os.replace(Path(scratch) / paths.module.name, paths.module)
    metadata = {"key": paths.key, "numba": numba.__version__,
                "cpu": _cpu()[0], "kernels": entries}
    scratch_file = paths.metadata.with_name(f".{paths.metadata.name}.{os.getpid()}")
    scratch_file.write_text(json.dumps(metadata, indent=1), encoding="utf-8")
    os.replace(scratch_file, paths.metadata)
    return metadata


def _remove_other_libraries(paths: LibraryPaths) -> None:
    for old in paths.directory.glob(f"{LIBRARY_STEM}_*"):
        if old.name not in (paths.module.name, paths.metadata.name):
            with contextlib.suppress(OSError):
                old.unlink()


def _build(paths: LibraryPaths) -> None:
    """:func:`build_library` in a child process, which keeps numba and LLVM (and any crash of
    theirs) out of the caller, e.g. Snakemake's main process."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(_PACKAGE_DIR.parent), *filter(None, [os.environ.get("PYTHONPATH")])])}
    child = subprocess.run([sys.executable, "-m", "mcng.aot", "--build", paths.key],
                           capture_output=True, text=True, env=env)
    if child.returncode != 0:
        lines = (child.stderr or child.stdout).strip().splitlines()
        raise RuntimeError(lines[-1] if lines else f"exit status {child.returncode}")


def ensure_library(stream: TextIO | None = None) -> Path | None:
    """Build the library for the current key unless it is there; its path, or None.

    Reports to ``stream`` what it does.  A build that fails (no C compiler, say) is reported,
    not raised: the kernels then run on numba's JIT, as they would without a library.
    """
    def say(text: str) -> None:
        if stream is not None:
            print(text, file=stream, flush=True)

    paths = current_paths()
    if paths.metadata.exists():
        return paths.module
    try:
        paths.directory.mkdir(parents=True, exist_ok=True)
        with _build_lock(paths.directory):
            if paths.metadata.exists():  # built meanwhile by another run
                return paths.module
            say(f"Compiling the kernels ahead of time (numba's pycc; once per change of their "
                f"source) into {paths.module} ...")
            start = time.perf_counter()
            _build(paths)
            _remove_other_libraries(paths)
    except Exception as error:  # any failure leaves the JIT in charge
        say(f"The kernels' ahead-of-time library could not be built ({type(error).__name__}: "
            f"{error}); they run on numba's JIT instead.")
        return None
    say(f"... done in {time.perf_counter() - start:.0f} s.")
    return paths.module


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    action = parser.add_mutually_exclusive_group()
    action.add_argument("--status", action="store_true",
                        help="only say whether the library for the current source is built")
    action.add_argument("--build", metavar="KEY",
                        help="build the library for KEY here, without the lock (what "
                             "ensure_library's child process does)")
    args = parser.parse_args(argv)
    paths = current_paths()
    if args.build is not None:
        if args.build != paths.key:
            sys.exit(f"asked to build the library {args.build}, but this source, numba and "
                     f"machine call for {paths.key}")
        build_library(paths)
        return 0
    if args.status:
        built = paths.metadata.exists()
        print(f"{paths.module}: {'built' if built else 'not built'} (key {paths.key})")
        return 0 if built else 1
    return 0 if ensure_library(sys.stdout) is not None else 1


if __name__ == "__main__":
    sys.exit(main())
