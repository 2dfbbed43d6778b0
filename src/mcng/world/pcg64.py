"""The camera's uniform noise draws: NumPy's PCG64 stream, computed by a kernel of ours.

A frame's noise is 27 648 uniform 16-bit values (every channel of the RGB image) drawn from the
environment's ``numpy.random.Generator``.  For the full 16-bit range NumPy fills them from the
bit generator's 64-bit outputs (:func:`uniform_uint16` says when), which ``random_raw`` makes
at 5-7 ns each here, a call through a function pointer per output.  :func:`_fill_raw` makes the
same outputs, bit for bit, in a compiled loop: 17-18 µs for a frame's 6 912 against 38-54
(2026-12-22).  It steps the generator's own state, in place, through the address NumPy gives
compiled code (:func:`_state_in_place`): reading ``bitgen.state`` into the kernel's words and
moving the generator past them with ``PCG64.advance`` had cost a third as much again, and a
frame took 0.88x the time without them (2026-12-22, eleventh session).

PCG64 is NumPy's 128-bit linear congruential generator with the XSL-RR output: the state steps
to ``state * MULTIPLIER + increment`` (mod 2^128) and each output is the xor of the new state's
halves rotated right by its top six bits.  numba has no 128-bit integer, so the step is an
intrinsic (:class:`mcng.common.jit.Intrinsic`) of LLVM's 128-bit arithmetic, which compiles to one
widening multiplication and two more; on the halves as 64-bit integers it took 1.7x as long.
"""

from __future__ import annotations

import ctypes
import sys
from typing import Any, NamedTuple

import numpy as np

from mcng.common.jit import Intrinsic, njit

# PCG64's multiplier (NumPy's PCG_DEFAULT_MULTIPLIER_128).
MULTIPLIER = 0x2360ED051FC65DA44385DF649FCCF645
_WORD = (1 << 64) - 1
_LITTLE_ENDIAN = sys.byteorder == "little"
# Where ``has_uint32`` and ``uinteger`` follow the state's pointer in NumPy's ``pcg64_state``.
_PENDING = ctypes.sizeof(ctypes.c_void_p)


def _step_in_python(state_high: Any, state_low: Any, increment_high: Any,
                    increment_low: Any) -> tuple[np.uint64, np.uint64]:
    """The state's step on its halves, as the intrinsic computes it (Python's integers)."""
    state = ((int(state_high) << 64 | int(state_low)) * MULTIPLIER
             + (int(increment_high) << 64 | int(increment_low))) & (1 << 128) - 1
    return np.uint64(state >> 64), np.uint64(state & _WORD)


def _step_intrinsic() -> Any:
    """numba's intrinsic of the step: LLVM's 128-bit multiply-add of the joined halves."""
    from llvmlite import ir
    from numba import types
    from numba.extending import intrinsic

    @intrinsic
    def step(typingctx: Any, state_high: Any, state_low: Any, increment_high: Any,
             increment_low: Any) -> Any:
        signature = types.UniTuple(types.uint64, 2)(types.uint64, types.uint64, types.uint64,
                                                    types.uint64)

        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            wide, word = ir.IntType(128), ir.IntType(64)

            def joined(high: Any, low: Any) -> Any:
                return builder.or_(builder.shl(builder.zext(high, wide), ir.Constant(wide, 64)),
                                   builder.zext(low, wide))

            state = builder.add(builder.mul(joined(args[0], args[1]),
                                            ir.Constant(wide, MULTIPLIER)),
                                joined(args[2], args[3]))
            high = builder.trunc(builder.lshr(state, ir.Constant(wide, 64)), word)
            return context.make_tuple(builder, signature.return_type,
                                      (high, builder.trunc(state, word)))

        return signature, codegen

    return step


_step = Intrinsic(_step_in_python, _step_intrinsic)


@njit(cache=True, exports=("void(u8[::1], u8[::1])",))
def _fill_raw(words, out):  # pragma: no cover - compiled
    """The next ``out.size`` outputs of the PCG64 state ``words`` into ``out``, and the state
    advanced past them left in ``words``.

    ``words`` is the state as NumPy keeps it on a little-endian machine: the 128-bit state's
    low and high halves, then the increment's (:func:`_state_in_place`).
    """
    state_low = words[0]
    state_high = words[1]
    increment_low = words[2]
    increment_high = words[3]
    for k in range(out.size):
        state_high, state_low = _step(state_high, state_low, increment_high, increment_low)
        mixed = state_high ^ state_low
        rotation = state_high >> np.uint64(58)
        out[k] = (mixed >> rotation) | (mixed << ((np.uint64(64) - rotation) & np.uint64(63)))
    words[0] = state_low
    words[1] = state_high


class _StateInPlace(NamedTuple):
    """A bit generator and two views into its C state: the 128-bit state and increment
    (``words``, :func:`_fill_raw`'s layout) and ``has_uint32``, ``uinteger`` (``pending``)."""

    bit_generator: np.random.PCG64
    words: np.ndarray
    pending: np.ndarray


# The last generator's views.  Holding the generator keeps the memory they view alive.
_last_in_place: _StateInPlace | None = None


def _state_in_place(bitgen: np.random.BitGenerator) -> _StateInPlace | None:
    """Views into ``bitgen``'s state, or None where its layout is not the one expected.

    ``PCG64.ctypes.state_address`` is NumPy's address of the generator's C state for compiled
    code: a pointer to the 128-bit state and increment, then ``has_uint32`` and ``uinteger``.
    Where the compiler has a 128-bit integer (GCC and Clang on 64-bit machines) each is two
    64-bit words, low half first on a little-endian machine; NumPy's emulation elsewhere
    stores the high half first.  So the views are taken only where both structs lie inside
    the generator object, as NumPy keeps them, and checked against ``bitgen.state`` before they
    are used; a generator laid out otherwise draws through NumPy instead.
    """
    global _last_in_place
    entry = _last_in_place
    if entry is not None and entry.bit_generator is bitgen:
        return entry
    if not _LITTLE_ENDIAN or type(bitgen) is not np.random.PCG64:
        return None
    address = bitgen.ctypes.state_address
    words_address = ctypes.c_void_p.from_address(address).value
    # NumPy keeps both structs inside the generator object; nothing outside it is ever read.
    if not (_inside(bitgen, address, _PENDING + 8) and _inside(bitgen, words_address, 32)):
        return None
    words = np.ctypeslib.as_array((ctypes.c_uint64 * 4).from_address(words_address))
    pending = np.ctypeslib.as_array((ctypes.c_uint32 * 2).from_address(address + _PENDING))
    state = bitgen.state
    expected = [state["state"]["state"] & _WORD, state["state"]["state"] >> 64,
                state["state"]["inc"] & _WORD, state["state"]["inc"] >> 64,
                state["has_uint32"], state["uinteger"]]
    if [int(value) for value in (*words, *pending)] != expected:
        return None
    entry = _last_in_place = _StateInPlace(bitgen, words, pending)
    return entry


def _inside(obj: object, address: int | None, size: int) -> bool:
    """Whether ``size`` bytes from ``address`` lie within the C struct of the object ``obj``
    (CPython: ``id`` is the object's address, ``__basicsize__`` its struct's size)."""
    start = id(obj)
    return address is not None and start <= address <= start + type(obj).__basicsize__ - size


def uniform_uint16(rng: np.random.Generator, size: int, out: np.ndarray | None = None
                   ) -> np.ndarray:
    """``rng.integers(0, 2**16, size, dtype=np.uint16)``: the same values, and the generator
    left in the same state, in about half the time.

    For the full 16-bit range NumPy fills the array from ``next_uint32`` halves (low half
    first), and PCG64's ``next_uint32`` returns the low then the high half of each 64-bit
    output; so on a little-endian machine the array is the raw 64-bit stream viewed as uint16
    whenever no half-used 32-bit word is pending in the generator and ``size`` is a multiple
    of 4 (then none is left pending either).  Those outputs come from :func:`_fill_raw`, into
    ``out`` (``size // 4`` uint64, C-contiguous) when given, stepping the generator's own
    state in place (:func:`_state_in_place`), under its lock as NumPy's draws are: reading
    ``bitgen.state`` and moving the generator on with ``advance`` took a third of the time
    of the draws themselves.  A used half-word NumPy keeps (``uinteger``) stays, as drawing
    raw outputs leaves it.  Otherwise, and for other bit generators, this calls
    ``rng.integers``.  The tests compare both, values and states, over many draws.
    """
    bitgen = rng.bit_generator
    in_place = _state_in_place(bitgen) if size % 4 == 0 else None
    if in_place is not None:
        n_words = size // 4
        if out is None:
            out = np.empty(n_words, dtype=np.uint64)
        elif out.shape != (n_words,) or out.dtype != np.uint64 or not out.flags.carray:
            raise ValueError(f"out: expected a C-contiguous uint64 array of {n_words}, got "
                             f"{out.dtype} {out.shape}")
        with bitgen.lock:
            if not in_place.pending[0]:
                _fill_raw(in_place.words, out)
                return out.view(np.uint16)
    return rng.integers(0, 2 ** 16, size=size, dtype=np.uint16)
