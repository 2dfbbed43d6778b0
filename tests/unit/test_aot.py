"""mcng.common.aot and mcng.common.jit: the ahead-of-time libraries give the JIT's bits, for exact
types only.

The libraries are built once per change of the kernels' source (10-25 s here), where the
workflow tests' workspaces find them too (tests/conftest.py points NUMBA_CACHE_DIR there).
"""

from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from mcng.common import aot, jit

SRC = Path(aot.__file__).resolve().parent

# A job's work in small: frames with noise (cast, render, unwrap, fields), the three gases, their
# winners, and the sensorimotor learning rules; saved, with whether numba was imported and the
# stage log's account of the kernels.
WORKLOAD = """
import sys
import numpy as np
from mcng.world.env import KheperaEnv
from mcng.learning.gas import NeuralGas
from mcng.learning.sensorimotor import SensorimotorArchitecture
from mcng.common.aot import usage_line

env = KheperaEnv(terminate_on_collision=False)
env.reset(seed=3)
commands = np.random.default_rng(4).integers(0, 3, 300)
frames = np.array([env.step(int(c))[0] for c in commands], dtype=np.float64)
out = {"frames": frames}
for control in ("none", "smoothed", "literal"):
    extra = {} if control == "none" else {"d_eff": 3.0}
    gas = NeuralGas(12, steps=20000, control=control, random_state=5, **extra).fit(frames)
    out[control] = gas.prototypes_
    out[control + "_winners"] = gas.predict(frames)
labels = out["literal_winners"]
architecture = SensorimotorArchitecture(12)
architecture.learn_batch(labels[:-1], commands[:-1], labels[1:], np.ones(labels.size - 1))
architecture.learn(1, 2, 3, -1.0, True)
out["competence"] = architecture.competence_
out["evaluation"] = architecture.evaluation_
np.savez(sys.argv[1], **out)
print("numba" in sys.modules)
print(usage_line(), end="")
"""


@pytest.fixture(scope="module")
def libraries() -> dict[str, Path]:
    """The libraries for the current source, built if they are not there."""
    paths = aot.ensure_libraries(sys.stderr)
    if not all(paths.values()):
        pytest.fail("an ahead-of-time library could not be built (see the captured stderr)")
    return paths


def run_workload(tmp_path: Path, switch: str) -> tuple[dict[str, np.ndarray], list[str]]:
    script = tmp_path / "workload.py"
    script.write_text(WORKLOAD, encoding="utf-8")
    result = tmp_path / f"out_{switch}.npz"
    env = {**os.environ, jit.AOT_SWITCH: switch}
    printed = subprocess.run([sys.executable, str(script), str(result)], capture_output=True,
                             text=True, check=True, env=env).stdout.splitlines()
    with np.load(result) as arrays:
        return {key: arrays[key] for key in arrays.files}, printed


def test_the_libraries_give_the_jits_bits_and_spare_numba(libraries: dict[str, Path],
                                                           tmp_path: Path):
    from_library, said_library = run_workload(tmp_path, "1")
    from_jit, said_jit = run_workload(tmp_path, "0")
    assert from_library.keys() == from_jit.keys()
    for key, value in from_jit.items():
        assert value.dtype == from_library[key].dtype, key
        assert value.tobytes() == from_library[key].tobytes(), key
    # With the libraries the job never imports numba; every kernel it called came from them.
    assert said_library[0] == "False"
    assert said_library[1].startswith("kernels: 9 from the ahead-of-time libraries")
    assert all(str(path) in said_library[1] for path in libraries.values())
    assert "JIT" not in said_library[1]
    assert said_jit[0] == "True"
    assert said_jit[1].startswith("kernels: 9 through numba's JIT (the ahead-of-time libraries "
                                  "are switched off: MCNG_AOT=0)")


@pytest.mark.parametrize("library", list(aot.LIBRARIES))
def test_the_metadata_lists_every_exported_kernel(libraries: dict[str, Path], library: str):
    paths = aot.current_paths(library)
    assert libraries[library] == paths.module
    metadata = json.loads(paths.metadata.read_text())
    assert metadata["key"] == aot.library_key(library)
    exported = {kernel.name: list(kernel.exports) for kernel in aot.exported_kernels(library)}
    assert exported and {name: [e["signature"] for e in entries]
                         for name, entries in metadata["kernels"].items()} == exported


def test_a_changed_source_finds_no_library(libraries: dict[str, Path], tmp_path: Path,
                                           monkeypatch: pytest.MonkeyPatch):
    """An edited kernel module changes its library's key, not the other's: the old library is
    not loaded (the JIT runs the new code until the library is built again)."""
    keys = {name: aot.library_key(name) for name in aot.LIBRARIES}
    edited = tmp_path / "gas.py"
    edited.write_text((SRC / "gas.py").read_text() + "\n# edited\n")
    source_files = aot._source_files
    monkeypatch.setattr(aot, "_source_files", lambda library: [
        edited if p.name == "gas.py" else p for p in source_files(library)])
    aot._loaded.cache_clear()
    try:
        assert aot.library_key("nets") != keys["nets"]
        assert aot.library_key("camera") == keys["camera"]
        loaded = aot._loaded("nets")
        assert loaded.module is None
        assert "no ahead-of-time library 'nets' for this source and machine" in loaded.status
    finally:
        monkeypatch.undo()
        aot._loaded.cache_clear()
    assert aot._loaded("nets").module is not None


def test_the_key_names_the_library_the_cpu_and_the_compiler(monkeypatch: pytest.MonkeyPatch):
    key = aot.library_key("nets")
    assert aot.library_key("camera") != key
    monkeypatch.setattr(aot, "_cpu", lambda: ("another machine", "host"))
    assert aot.library_key("nets") != key
    monkeypatch.undo()
    monkeypatch.setattr(aot, "_compiler_versions", lambda: ["numba 0.0", "llvmlite 0.0"])
    assert aot.library_key("nets") != key


# --- routing a call: exact types to the library, anything else to the JIT -------------------


def twice_py(x, out):  # pragma: no cover - compiled
    out[:] = 2.0 * x


def kernel_with_library_form() -> tuple[jit.Kernel, Callable[..., None], list[str]]:
    """A kernel (not among the module's kernels) and a library form of it that records its
    calls in the list and then runs the Python function."""
    kernel = jit.Kernel(twice_py, {}, ())
    jit.KERNELS.remove(kernel)
    calls: list[str] = []

    def library_form(*args):
        calls.append("library")
        return twice_py(*args)

    return kernel, library_form, calls


def make_routed(checks_of: list[tuple]) -> tuple[jit.Kernel, list[str]]:
    """A kernel whose calls are routed to its recording library form or to the JIT."""
    kernel, library_form, calls = kernel_with_library_form()
    kernel._call = jit._route(kernel, [(library_form, jit.argument_checks(checks_of))])
    return kernel, calls


@pytest.mark.parametrize(("x", "out", "where"), [
    (np.arange(4.0), np.zeros(4), "library"),
    (np.arange(4), np.zeros(4), "jit"),  # int64 has float64's item size: unboxing would not see
    (np.arange(8.0)[::2], np.zeros(4), "jit"),  # not contiguous
    (np.arange(4.0).reshape(1, 4), np.zeros((1, 4)), "jit"),  # another ndim
    (np.arange(4.0, dtype=np.float32), np.zeros(4), "jit"),
], ids=["exact", "int64", "strided", "2-d", "float32"])
def test_only_exact_types_reach_the_library(x, out, where):
    kernel, calls = make_routed([("array", "float64", 1), ("array", "float64", 1)])
    kernel(x, out)
    assert calls == (["library"] if where == "library" else [])
    assert kernel.used == {where}
    np.testing.assert_array_equal(out.ravel(), 2.0 * x.ravel())


@pytest.mark.parametrize(("x", "where"), [(np.arange(4.0), "library"), (np.arange(4), "jit")],
                         ids=["exact", "int64"])
def test_a_resolved_kernel_checks_the_types_once(x, where, monkeypatch: pytest.MonkeyPatch):
    kernel, library_form, calls = kernel_with_library_form()
    checks = jit.argument_checks([("array", "float64", 1), ("array", "float64", 1)])
    monkeypatch.setattr(kernel, "_compiled_forms", lambda: [(library_form, checks)])
    monkeypatch.setattr(jit.Kernel, "dispatcher", property(lambda self: self.py_func))
    function = kernel.resolve(x, np.zeros(4))
    assert function is (library_form if where == "library" else twice_py)
    assert kernel.used == {where}
    out = np.zeros(4)
    for _ in range(3):  # no check at the calls: the library form is called as it is
        function(x, out)
    assert calls == (["library"] * 3 if where == "library" else [])
    np.testing.assert_array_equal(out, 2.0 * x)


def test_a_read_only_array_goes_to_the_jit():
    kernel, calls = make_routed([("array", "float64", 1), ("array", "float64", 1)])
    x = np.arange(3.0)
    x.flags.writeable = False
    kernel(x, np.zeros(3))
    assert calls == [] and kernel.used == {"jit"}


@pytest.mark.parametrize(("value", "kind", "exact"), [
    (1.5, "float64", True), (np.float64(1.5), "float64", True), (1, "float64", False),
    (np.float32(1.5), "float64", False), (3, "int64", True), (np.int64(3), "int64", True),
    (True, "int64", False), (3.0, "int64", False), (True, "bool", True),
    (np.bool_(False), "bool", True), (1, "bool", False),
])
def test_scalars_must_be_of_the_exported_type(value, kind, exact):
    assert jit._exact_types((value,), jit.argument_checks([("scalar", kind)])) is exact


def test_the_wrong_number_of_arguments_is_not_exact():
    checks = jit.argument_checks([("scalar", "float64")])
    assert not jit._exact_types((), checks)
    assert not jit._exact_types((1.0, 2.0), checks)


def test_a_kernel_calling_a_kernel_compiles_on_the_jit():
    """Without the library, a kernel's call of another kernel is typed through its dispatcher."""
    @jit.njit
    def inner(x):
        return x + 1.0

    @jit.njit
    def outer(x):
        return inner(x) * 2.0

    try:
        assert outer(1.5) == 5.0
        assert outer.used == {"jit"}
    finally:
        jit.KERNELS.remove(inner)
        jit.KERNELS.remove(outer)


# --- what can be exported, and building ------------------------------------------------------


@pytest.mark.parametrize("signature", ["void(f8[:])", "void(f8[::1], f4)", "void(i4)",
                                       "void(Array(float64, 1, 'C', readonly=True))"])
def test_unexportable_types_are_refused_by_name(signature):
    with pytest.raises(ValueError, match=r"k\.name: export .* argument"):
        aot.argument_types(signature, "k.name")


def test_exportable_types():
    assert aot.argument_types("f4[::1](f8, i8, b1, u2[:, ::1])", "k") == [
        ("scalar", "float64"), ("scalar", "int64"), ("scalar", "bool"), ("array", "uint16", 2)]


def test_every_module_with_kernels_is_compiled_and_reads_only_its_own_library():
    """A library's key hashes the files of its modules; so every module that defines a kernel
    is in a library, and its kernels take nothing from a module of ours outside that library
    (that module's edit would not change the key, nor would its kernels be compiled in)."""
    library_of = {module: name for name, modules in aot.LIBRARIES.items() for module in modules}
    defining = set()
    for path in sorted(SRC.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        imports = {alias.asname or alias.name: node.module for node in ast.walk(tree)
                   if isinstance(node, ast.ImportFrom) and node.module
                   and node.module.startswith("mcng") for alias in node.names}
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef) and any(
                    "njit" in ast.unparse(d) for d in node.decorator_list):
                module = f"mcng.{path.stem}"
                defining.add(module)
                own = aot.LIBRARIES.get(library_of.get(module, ""), ())
                names = {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}
                foreign = {name: imports[name] for name in names if name in imports
                           and imports[name] not in (*own, "mcng.common.jit")}
                assert not foreign, f"{path.name}: kernel {node.name} reads {foreign}"
    assert defining == set(aot.KERNEL_MODULES)


def test_an_export_with_other_options_is_refused(monkeypatch: pytest.MonkeyPatch):
    kernel = jit.Kernel(twice_py, {"fastmath": True}, ("void(f8[::1], f8[::1])",))
    try:
        # Defined here: make this module a library's.
        monkeypatch.setitem(aot.LIBRARIES, "test", (__name__,))
        with pytest.raises(ValueError, match="option fastmath=True cannot be exported"):
            aot.exported_kernels("test")
    finally:
        jit.KERNELS.remove(kernel)


def fake_build(missing: list[aot.LibraryPaths], builds: list[list[str]],
               seconds: float = 0.3) -> dict[str, Exception | None]:
    builds.append([paths.library for paths in missing])
    time.sleep(seconds)
    for paths in missing:
        paths.module.write_bytes(b"")
        paths.metadata.write_text(json.dumps({"key": paths.key, "kernels": {}}))
    return {paths.library: None for paths in missing}


def test_concurrent_runs_build_once(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    builds: list[list[str]] = []
    monkeypatch.setattr(aot, "_build", lambda missing: fake_build(missing, builds))
    results: list[dict[str, Path | None]] = []
    threads = [threading.Thread(target=lambda: results.append(aot.ensure_libraries()))
               for _ in range(3)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert builds == [list(aot.LIBRARIES)]  # one build, of both libraries at once
    expected = {name: tmp_path / "mcng_aot" / aot.current_paths(name).module.name
                for name in aot.LIBRARIES}
    assert results == [expected] * 3


def test_a_build_that_fails_leaves_the_jit_in_charge(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch,
                                                     capsys: pytest.CaptureFixture[str]):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))

    def camera_fails(missing):
        errors = fake_build([p for p in missing if p.library == "nets"], [], 0.0)
        return {**errors, "camera": RuntimeError(
            "distutils.errors.CompileError: command 'gcc' failed")}

    monkeypatch.setattr(aot, "_build", camera_fails)
    paths = aot.ensure_libraries(sys.stdout)
    assert paths["camera"] is None and paths["nets"] is not None
    said = capsys.readouterr().out
    assert ("library 'camera' could not be built (RuntimeError: distutils.errors.CompileError: "
            "command 'gcc' failed); its kernels run on numba's JIT instead") in said
    assert not aot.current_paths("camera").metadata.exists()


def test_the_child_refuses_another_key_and_the_parent_reports_its_error(tmp_path: Path):
    child = aot._start_build(aot.LibraryPaths("nets", "0123456789abcdef", tmp_path))
    with pytest.raises(RuntimeError, match="asked to build the library 'nets' for key "
                                           "0123456789abcdef, but this source"):
        aot._finish_build(child)


def test_a_new_build_keeps_only_its_newest_old_builds_for_this_cpu(tmp_path: Path,
                                                                   monkeypatch: pytest.MonkeyPatch):
    """Of the rebuilt library's old builds for this CPU only the newest KEEP_BUILDS - 1 stay
    (checkouts sharing a cache do not remove each other's); the other library's, and builds for
    another CPU (a cluster node of another kind, on a shared file system), stay."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    directory = tmp_path / "mcng_aot"
    directory.mkdir()
    nets = aot.current_paths("nets")
    nets.module.write_bytes(b"")
    nets.metadata.write_text("{}")  # current: not rebuilt, its old builds left alone
    suffix = ".cpython-311-x86_64-linux-gnu.so"
    old = {}
    here = aot._cpu()[0]
    builds = [("camera", f"{age:016x}", here, age) for age in range(1, aot.KEEP_BUILDS + 2)]
    builds += [("camera", "fedcba9876543210", "another machine", 99),
               ("nets", "0123456789abcdef", here, 99)]
    for name, key, cpu, age in builds:
        stem = directory / f"mcng_kernels_{name}_{key}"
        stem.with_name(stem.name + suffix).write_text("")
        stem.with_name(stem.name + ".json").write_text(json.dumps({"cpu": cpu}))
        stamp = 1_700_000_000 - 1000 * age  # age 1 the newest
        os.utime(stem.with_name(stem.name + ".json"), (stamp, stamp))
        old[(name, key)] = stem
    monkeypatch.setattr(aot, "_build", lambda missing: fake_build(missing, [], 0.0))
    paths = aot.ensure_libraries()
    assert all(path is not None and path.exists() for path in paths.values())
    remaining = {where for where, stem in old.items()
                 if stem.with_name(stem.name + ".json").exists()
                 and stem.with_name(stem.name + suffix).exists()}
    kept_here = {("camera", f"{age:016x}") for age in range(1, aot.KEEP_BUILDS)}
    assert remaining == kept_here | {("camera", "fedcba9876543210"), ("nets", "0123456789abcdef")}
    gone = {("camera", f"{age:016x}") for age in range(aot.KEEP_BUILDS, aot.KEEP_BUILDS + 2)}
    assert not any(path.name.startswith(old[where].name) for where in gone
                   for path in directory.iterdir())
