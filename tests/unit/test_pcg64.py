"""The noise draws of mcng.world.pcg64 against NumPy's: the same values and the same generator
state."""

from __future__ import annotations

import numpy as np
import pytest

from mcng.world import pcg64
from mcng.world.pcg64 import _fill_raw, _step, _step_in_python, uniform_uint16

FRAME = 27648  # a 96 x 96 RGB image's draws


def raw_draws(rng: np.random.Generator, size: int) -> np.ndarray:
    """The draws as the camera made them before this module: NumPy's ``random_raw``."""
    if size % 4 == 0 and not rng.bit_generator.state["has_uint32"]:
        return rng.bit_generator.random_raw(size // 4).view(np.uint16)
    return rng.integers(0, 2 ** 16, size=size, dtype=np.uint16)


def assert_same_stream(ours: np.random.Generator, theirs: np.random.Generator) -> None:
    """The same draws from here on: the same 128-bit state and pending half-word, if any (a
    stale half-word, left after it was used, is never read again)."""
    state, other = ours.bit_generator.state, theirs.bit_generator.state
    assert state["state"] == other["state"]
    assert state["has_uint32"] == other["has_uint32"]
    if state["has_uint32"]:
        assert state["uinteger"] == other["uinteger"]


def test_uniform_uint16_equals_integers_over_mixed_draws():
    """The values of ``integers``; the state ``random_raw`` leaves (the former draws, whose
    states the trial frames record), stale half-word and all."""
    ours, numpys, raw = (np.random.default_rng(3) for _ in range(3))
    words = np.empty(FRAME // 4, dtype=np.uint64)
    kinds = set()
    for k in range(200):
        # Interleave the other draws the environment makes, including 32-bit ones that
        # leave half a word pending (small-range integers) and odd sizes.
        for rng in (ours, numpys, raw):
            rng.random()
            if k % 3 == 0:
                rng.integers(0, 3)
        state = ours.bit_generator.state
        kinds.add((bool(state["has_uint32"]), bool(state["uinteger"])))
        size = FRAME if k % 5 else FRAME - 2
        out = words if size == FRAME and k % 2 else None
        drawn = uniform_uint16(ours, size, out)
        np.testing.assert_array_equal(drawn, numpys.integers(0, 2 ** 16, size=size,
                                                             dtype=np.uint16))
        np.testing.assert_array_equal(drawn, raw_draws(raw, size))
        assert ours.bit_generator.state == raw.bit_generator.state
        assert_same_stream(ours, numpys)
    # Drawn from every kind of state: a half-word pending, a stale one (none is never seen
    # once a 32-bit draw was made: NumPy keeps the used half-word).
    assert kinds == {(True, True), (False, True)}
    fresh, numpy_fresh, raw_fresh = (np.random.default_rng(4) for _ in range(3))
    for _ in range(5):
        drawn = uniform_uint16(fresh, FRAME)
        np.testing.assert_array_equal(drawn, numpy_fresh.integers(0, 2 ** 16, FRAME,
                                                                  dtype=np.uint16))
        np.testing.assert_array_equal(drawn, raw_draws(raw_fresh, FRAME))
        assert fresh.bit_generator.state == raw_fresh.bit_generator.state
        assert fresh.bit_generator.state["uinteger"] == 0
        assert_same_stream(fresh, numpy_fresh)
    assert fresh.random() == numpy_fresh.random() == raw_fresh.random()


def test_the_kernel_gives_numpys_raw_outputs_and_its_state():
    rng = np.random.default_rng(12345)
    inner = rng.bit_generator.state["state"]
    words = np.array([inner["state"] & (2 ** 64 - 1), inner["state"] >> 64,
                      inner["inc"] & (2 ** 64 - 1), inner["inc"] >> 64], dtype=np.uint64)
    out = np.empty(1000, dtype=np.uint64)
    _fill_raw(words, out)
    np.testing.assert_array_equal(out, rng.bit_generator.random_raw(1000))
    after = rng.bit_generator.state["state"]["state"]
    assert (int(words[1]) << 64 | int(words[0])) == after
    assert (int(words[3]) << 64 | int(words[2])) == inner["inc"]


def counting_kernel(monkeypatch) -> list[int]:
    """Count the calls of the compiled fill (the in-place path) from here on."""
    calls = []
    kernel = pcg64._fill_raw

    def fill(words, out):
        calls.append(out.size)
        kernel(words, out)

    monkeypatch.setattr(pcg64, "_fill_raw", fill)
    return calls


def test_the_draws_step_the_generators_own_state(monkeypatch):
    """The fill runs on the generator's state in place, with no pass through ``bitgen.state``,
    and the generator then draws on as NumPy's would; another generator gets its own views."""
    calls = counting_kernel(monkeypatch)
    first, second = np.random.default_rng(21), np.random.default_rng(22)
    twins = np.random.default_rng(21), np.random.default_rng(22)
    assert pcg64._state_in_place(first.bit_generator) is not None  # the layout is NumPy's here
    for k in range(6):
        ours, numpys = (first, twins[0]) if k % 2 else (second, twins[1])
        np.testing.assert_array_equal(uniform_uint16(ours, FRAME),
                                      numpys.integers(0, 2 ** 16, FRAME, dtype=np.uint16))
        assert ours.random() == numpys.random()
        assert_same_stream(ours, numpys)
    assert calls == [FRAME // 4] * 6


def test_a_generator_of_another_layout_draws_through_numpy(monkeypatch):
    """Where the views do not show the generator's state (here: read at the wrong offset),
    the draws are NumPy's own, values and state."""
    calls = counting_kernel(monkeypatch)
    monkeypatch.setattr(pcg64, "_last_in_place", None)
    monkeypatch.setattr(pcg64, "_PENDING", 0)
    ours, numpys = np.random.default_rng(5), np.random.default_rng(5)
    assert pcg64._state_in_place(ours.bit_generator) is None
    np.testing.assert_array_equal(uniform_uint16(ours, FRAME),
                                  numpys.integers(0, 2 ** 16, FRAME, dtype=np.uint16))
    assert ours.bit_generator.state == numpys.bit_generator.state
    other = np.random.Generator(np.random.PCG64DXSM(5))
    assert pcg64._state_in_place(other.bit_generator) is None
    assert calls == []


def test_the_step_from_python_is_the_intrinsics():
    """A kernel run as Python (NUMBA_DISABLE_JIT) steps the state as the compiled one."""
    rng = np.random.default_rng(7)
    start = rng.integers(0, 2 ** 63, size=4, dtype=np.uint64) * np.uint64(2) + np.uint64(1)
    compiled_words, python_words = start.copy(), start.copy()
    compiled, python = np.empty(50, np.uint64), np.empty(50, np.uint64)
    _fill_raw(compiled_words, compiled)
    _fill_raw.py_func(python_words, python)  # the Python step through _step's __call__
    np.testing.assert_array_equal(compiled, python)
    np.testing.assert_array_equal(compiled_words, python_words)
    assert _step(*start) == _step_in_python(*start)


@pytest.mark.parametrize("out", [np.empty(FRAME // 4 - 1, np.uint64),
                                 np.empty(FRAME // 4, np.int64),
                                 np.empty(FRAME // 2, np.uint64)[::2]])
def test_a_wrong_buffer_is_refused(out):
    rng = np.random.default_rng(0)
    before = rng.bit_generator.state
    with pytest.raises(ValueError, match="out: expected a C-contiguous uint64 array of 6912"):
        uniform_uint16(rng, FRAME, out)
    assert rng.bit_generator.state == before  # nothing drawn


def test_the_state_is_read_only_inside_the_generator_object():
    """The views are taken only where NumPy's structs lie within the generator object."""
    bitgen = np.random.PCG64(1)
    address = bitgen.ctypes.state_address
    size = type(bitgen).__basicsize__
    assert pcg64._inside(bitgen, address, 16)
    assert pcg64._inside(bitgen, id(bitgen), size)
    assert not pcg64._inside(bitgen, id(bitgen), size + 1)
    assert not pcg64._inside(bitgen, id(bitgen) - 1, 8)
    assert not pcg64._inside(bitgen, None, 8)
    assert not pcg64._inside(bitgen, id(np.random.PCG64(2)), 8)
