"""The kernels' ahead-of-time libraries: numba's ``pycc``, once per change of their source.

:func:`ensure_libraries` compiles every kernel that names ``exports`` (see :mod:`mcng.common.jit`)
into an extension module per library of :data:`LIBRARIES` (the camera's kernels and the
nets'), ``mcng_kernels_<library>_<key>``, with numba's ``pycc``, the libraries side by side in
child processes.  The workflow calls it once before a run's first job (``onstart`` in
``workflow/rules/common.smk``), so the jobs load the libraries in a millisecond instead of
importing numba and loading its registries; ``python -m mcng.common.aot`` does the same by hand.
Building takes 10-25 s here (2026-12-18) and needs a C compiler; without one the kernels simply
stay on numba's JIT.

A library's *key* names what it was compiled from: the source files of its modules (a test
checks that their kernels read nothing from elsewhere), numba's and llvmlite's versions, the
Python ABI and the CPU.  Like numba's own cache, a library is compiled for the CPU it is built
on (``target_cpu = "host"``, the JIT's choice too), so the key includes the CPU's model and
feature flags; a machine that differs (a cluster node of another kind) finds no library for
its key and uses the JIT.  A library whose key does not match is never loaded, so an edited
kernel never runs stale code: until its library is built again, its calls go to the JIT.

The libraries and their metadata (``.json``: per kernel, the exported names and argument
types) live beside numba's cache: in ``$NUMBA_CACHE_DIR/mcng_aot`` if that is set, else in
``src/mcng/__pycache__/aot``.  A library's metadata is written last, atomically, and marks it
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

from mcng.common.jit import AOT_SWITCH, KERNELS, Kernel, aot_allowed, argument_checks

# The modules that define kernels, in the libraries compiled from them: the camera's and the
# nets' (two libraries, built side by side, and an edit rebuilds only its own).  A kernel may
# call kernels of its own library only.
LIBRARIES: dict[str, tuple[str, ...]] = {
    "camera": ("mcng.world.normal_quantile", "mcng.world.raycast", "mcng.world.pcg64",
    "mcng.world.camera"),
    "nets": ("mcng.learning.gas", "mcng.learning.sensorimotor"),
}
KERNEL_MODULES = tuple(module for modules in LIBRARIES.values() for module in modules)
LIBRARY_STEM = "mcng_kernels"
# Builds of one library kept per CPU: the current one and the newest of other sources.
KEEP_BUILDS = 3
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


def _source_files(library: str) -> list[Path]:
    return [_PACKAGE_DIR / f"{name.rpartition('.')[2]}.py" for name in LIBRARIES[library]]


def library_of(kernel: Kernel) -> str | None:
    """The library ``kernel`` belongs to (by its module), or None."""
    module = kernel.py_func.__module__
    return next((name for name, modules in LIBRARIES.items() if module in modules), None)


def library_key(library: str) -> str:
    """The key of ``library`` that the current source, numba, Python and CPU call for."""
    digest = hashlib.sha256(library.encode() + b"\0")
    for path in _source_files(library):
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
    """A library's extension module and its metadata, for one key."""

    library: str
    key: str
    directory: Path

    @property
    def module_name(self) -> str:
        return f"{LIBRARY_STEM}_{self.library}_{self.key}"

    @property
    def module(self) -> Path:
        return self.directory / (self.module_name + importlib.machinery.EXTENSION_SUFFIXES[0])

    @property
    def metadata(self) -> Path:
        return self.directory / f"{self.module_name}.json"


def current_paths(library: str) -> LibraryPaths:
    """Where ``library`` for the current key is (or would be)."""
    return LibraryPaths(library, library_key(library), library_dir())


@dataclass
class _Loaded:
    module: ModuleType | None
    kernels: dict[str, list[dict[str, Any]]]
    status: str


@functools.cache
def _loaded(library: str) -> _Loaded:
    """This process's ``library``, loaded once; ``module`` None (and why) if there is none."""
    try:
        paths = current_paths(library)
    except (OSError, ImportError) as error:
        return _Loaded(None, {}, f"no library key ({error})")
    try:
        metadata = json.loads(paths.metadata.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return _Loaded(None, {}, f"no ahead-of-time library {library!r} for this source and "
                                 f"machine ({paths.metadata.name} not in {paths.directory})")
    spec = importlib.util.spec_from_file_location(paths.module_name, paths.module)
    if spec is None or spec.loader is None or metadata.get("key") != paths.key:
        return _Loaded(None, {}, f"{paths.metadata} does not describe {paths.module.name}")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return _Loaded(module, metadata["kernels"], str(paths.module))


def compiled_forms(kernel: Kernel) -> list[tuple[Callable[..., Any], tuple[Any, ...]]]:
    """The library's functions for ``kernel``, each with its argument types; [] if none."""
    library = library_of(kernel)
    loaded = _loaded(library) if library is not None else None
    if loaded is None or loaded.module is None:
        return []
    return [(getattr(loaded.module, entry["export"]), argument_checks(entry["types"]))
            for entry in loaded.kernels.get(kernel.name, [])]


def jit_reason(kernels: list[Kernel]) -> str:
    """Why ``kernels`` went to the JIT: switched off, no library, or other argument types."""
    if os.environ.get(AOT_SWITCH, "1") == "0":
        return f"the ahead-of-time libraries are switched off: {AOT_SWITCH}=0"
    if not aot_allowed():
        return "NUMBA_DISABLE_JIT is set: the kernels run as Python"
    libraries = sorted({library_of(k) or "" for k in kernels})
    missing = [_loaded(name).status for name in libraries
               if name and _loaded(name).module is None]
    return "; ".join(missing) if missing else "arguments of types the libraries do not export"


def usage_line() -> str:
    """Where this process's kernel calls went, for a stage's log; "" if it called none."""
    library = [k for k in KERNELS if "library" in k.used]
    jit = [k for k in KERNELS if "jit" in k.used]
    if not library and not jit:
        return ""
    parts = []
    if library:
        files = sorted({_loaded(library_of(k) or "").status for k in library})
        parts.append(f"{len(library)} from the ahead-of-time "
                     f"{'library' if len(files) == 1 else 'libraries'} {', '.join(files)}")
    if jit:
        parts.append(f"{len(jit)} through numba's JIT ({jit_reason(jit)}): "
                     f"{', '.join(sorted(k.name for k in jit))}")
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


def exported_kernels(library: str) -> list[Kernel]:
    """Every kernel of ``library``'s modules that names signatures to export."""
    modules = LIBRARIES[library]
    for name in modules:
        importlib.import_module(name)
    kernels = [k for k in KERNELS if k.exports and k.py_func.__module__ in modules]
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
        for kernel in exported_kernels(paths.library):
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
    """Remove the library's builds for other keys of this CPU (an older source or numba) but
    the newest :data:`KEEP_BUILDS`, the one just built among them.

    Two checkouts (or branches) whose kernels differ and that share a cache (one
    ``NUMBA_CACHE_DIR``) would otherwise remove each other's build at every run and rebuild
    their own (10-25 s).  A build for another CPU stays: on a cluster's shared file system the
    login node's library and a compute node's of another kind live side by side.
    """
    cpu = _cpu()[0]
    stem = f"{LIBRARY_STEM}_{paths.library}_"
    builds = []
    for metadata in paths.directory.glob(f"{stem}*.json"):
        if metadata == paths.metadata:
            continue
        with contextlib.suppress(OSError, ValueError):
            if json.loads(metadata.read_text(encoding="utf-8")).get("cpu") != cpu:
                continue
        with contextlib.suppress(OSError):
            builds.append((metadata.stat().st_mtime_ns, metadata))
    builds.sort(reverse=True)
    for _, metadata in builds[KEEP_BUILDS - 1:]:
        for old in paths.directory.glob(f"{metadata.stem}.*"):
            with contextlib.suppress(OSError):
                old.unlink()


def _start_build(paths: LibraryPaths) -> subprocess.Popen[str]:
    """:func:`build_library` in a child process, which keeps numba and LLVM (and any crash of
    theirs) out of the caller, e.g. Snakemake's main process."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(_PACKAGE_DIR.parent), *filter(None, [os.environ.get("PYTHONPATH")])])}
    return subprocess.Popen([sys.executable, "-m", "mcng.common.aot", "--build", paths.library,
                             paths.key], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env)


def _finish_build(child: subprocess.Popen[str]) -> None:
    """Wait for a build's child; its last line of error output if it failed."""
    out, err = child.communicate()
    if child.returncode != 0:
        lines = (err or out).strip().splitlines()
        raise RuntimeError(lines[-1] if lines else f"exit status {child.returncode}")


def _build(missing: list[LibraryPaths]) -> dict[str, Exception | None]:
    """Build the ``missing`` libraries side by side; per library, the error if its build failed."""
    children = {}
    errors: dict[str, Exception | None] = {}
    for paths in missing:
        try:
            children[paths.library] = _start_build(paths)
        except OSError as error:
            errors[paths.library] = error
    for library, child in children.items():
        try:
            _finish_build(child)
            errors[library] = None
        except RuntimeError as error:
            errors[library] = error
    return errors


def ensure_libraries(stream: TextIO | None = None) -> dict[str, Path | None]:
    """Build each library for its current key unless it is there; per library its path, or None.

    Reports to ``stream`` what it does.  A build that fails (no C compiler, say) is reported,
    not raised: that library's kernels then run on numba's JIT, as they would without it.
    """
    def say(text: str) -> None:
        if stream is not None:
            print(text, file=stream, flush=True)

    current = {name: current_paths(name) for name in LIBRARIES}
    built = {name: paths.module for name, paths in current.items() if paths.metadata.exists()}
    if len(built) == len(current):
        return dict(built)
    directory = library_dir()
    errors: dict[str, Exception | None] = {}
    try:
        directory.mkdir(parents=True, exist_ok=True)
        with _build_lock(directory):
            # Whatever another run built meanwhile is there now.
            missing = [paths for paths in current.values() if not paths.metadata.exists()]
            if missing:
                say(f"Compiling the kernels ahead of time (numba's pycc; once per change of "
                    f"their source) into {directory}: "
                    f"{', '.join(paths.module.name for paths in missing)} ...")
                start = time.perf_counter()
                errors = _build(missing)
                for paths in missing:
                    if errors[paths.library] is None:
                        _remove_other_libraries(paths)
                say(f"... done in {time.perf_counter() - start:.0f} s.")
    except OSError as error:  # no directory, no lock: every missing library fails alike
        errors = {name: error for name in current if name not in built}
    for name, error in errors.items():
        if error is not None:
            say(f"The kernels' ahead-of-time library {name!r} could not be built "
                f"({type(error).__name__}: {error}); its kernels run on numba's JIT instead.")
    return {name: paths.module if paths.metadata.exists() else None
            for name, paths in current.items()}


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    action = parser.add_mutually_exclusive_group()
    action.add_argument("--status", action="store_true",
                        help="only say whether the libraries for the current source are built")
    action.add_argument("--build", nargs=2, metavar=("LIBRARY", "KEY"),
                        help="build LIBRARY for KEY here, without the lock (what "
                             "ensure_libraries' child processes do)")
    args = parser.parse_args(argv)
    if args.build is not None:
        library, key = args.build
        if library not in LIBRARIES:
            sys.exit(f"no library {library!r}; the libraries are {', '.join(LIBRARIES)}")
        paths = current_paths(library)
        if key != paths.key:
            sys.exit(f"asked to build the library {library!r} for key {key}, but this source, "
                     f"numba and machine call for {paths.key}")
        build_library(paths)
        return 0
    if args.status:
        statuses = {name: current_paths(name) for name in LIBRARIES}
        for paths in statuses.values():
            built = "built" if paths.metadata.exists() else "not built"
            print(f"{paths.module}: {built} (key {paths.key})")
        return 0 if all(p.metadata.exists() for p in statuses.values()) else 1
    return 0 if all(ensure_libraries(sys.stdout).values()) else 1


if __name__ == "__main__":
    sys.exit(main())
