"""The camera's uniform noise draws: NumPy's PCG64 stream, computed by a kernel of ours.

A frame's noise is 27 648 uniform 16-bit values (every channel of the RGB image) drawn from the
environment's ``numpy.random.Generator``.  For the full 16-bit range NumPy fills them from the
bit generator's 64-bit outputs (:func:`uniform_uint16` says when), which ``random_raw`` makes
at 5-7 ns each here, a call through a function pointer per output.  :func:`_fill_raw` makes the
same outputs, bit for bit, in a compiled loop: 17-18 µs for a frame's 6 912 against 38-54
(2026-12-22), and the generator is then moved past them with ``PCG64.advance``.

PCG64 is NumPy's 128-bit linear congruential generator with the XSL-RR output: the state steps
to ``state * MULTIPLIER + increment`` (mod 2^128) and each output is the xor of the new state's
halves rotated right by its top six bits.  numba has no 128-bit integer, so the step is an
intrinsic (:class:`mcng.jit.Intrinsic`) of LLVM's 128-bit arithmetic, which compiles to one
widening multiplication and two more; on the halves as 64-bit integers it took 1.7x as long.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from mcng.jit import Intrinsic, njit

# PCG64's multiplier (NumPy's PCG_DEFAULT_MULTIPLIER_128).
MULTIPLIER = 0x2360ED051FC65DA44385DF649FCCF645
_WORD = (1 << 64) - 1
_LITTLE_ENDIAN = sys.byteorder == "little"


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
    """The next ``out.size`` outputs of the PCG64 state ``words`` (state high, low, increment
    high, low) into ``out``; the state advanced past them is left in ``words``."""
    state_high = words[0]
    state_low = words[1]
    increment_high = words[2]
    increment_low = words[3]
    for k in range(out.size):
        state_high, state_low = _step(state_high, state_low, increment_high, increment_low)
        mixed = state_high ^ state_low
        rotation = state_high >> np.uint64(58)
        out[k] = (mixed >> rotation) | (mixed << ((np.uint64(64) - rotation) & np.uint64(63)))
    words[0] = state_high
    words[1] = state_low


def uniform_uint16(rng: np.random.Generator, size: int, out: np.ndarray | None = None
                   ) -> np.ndarray:
    """``rng.integers(0, 2**16, size, dtype=np.uint16)``: the same values, and the generator
    left in the same state, in about half the time.

    For the full 16-bit range NumPy fills the array from ``next_uint32`` halves (low half
    first), and PCG64's ``next_uint32`` returns the low then the high half of each 64-bit
    output; so on a little-endian machine the array is the raw 64-bit stream viewed as uint16
    whenever no half-used 32-bit word is pending in the generator and ``size`` is a multiple
    of 4 (then none is left pending either).  Those outputs come from :func:`_fill_raw`, into
    ``out`` (``size // 4`` uint64, C-contiguous) when given, and the generator is advanced past
    them.  Otherwise, and for other bit generators, this calls ``rng.integers``.  The tests
    compare both, values and states, over many draws.
    """
    bitgen = rng.bit_generator
    if size % 4 == 0 and _LITTLE_ENDIAN and type(bitgen) is np.random.PCG64:
        state = bitgen.state
        if not state["has_uint32"]:
            n_words = size // 4
            if out is None:
                out = np.empty(n_words, dtype=np.uint64)
            elif out.shape != (n_words,) or out.dtype != np.uint64 or not out.flags.carray:
                raise ValueError(f"out: expected a C-contiguous uint64 array of {n_words}, got "
                                 f"{out.dtype} {out.shape}")
            inner = state["state"]
            words = np.array([inner["state"] >> 64, inner["state"] & _WORD,
                              inner["inc"] >> 64, inner["inc"] & _WORD], dtype=np.uint64)
            _fill_raw(words, out)
            _move_past(bitgen, state, words, n_words)
            return out.view(np.uint16)
    return rng.integers(0, 2 ** 16, size=size, dtype=np.uint16)


def _move_past(bitgen: np.random.PCG64, state: dict[str, Any], words: np.ndarray,
               n_words: int) -> None:
    """Leave ``bitgen`` as drawing ``n_words`` raw outputs from ``state`` would (``words``: the
    state after them).  ``advance`` is the quick way, but it also clears the stale half-word a
    32-bit draw leaves behind, which drawing keeps (and a saved state shows): where there is
    one, the state is set whole."""
    if not state["uinteger"]:
        bitgen.advance(n_words)
        return
    bitgen.state = {**state, "state": {"state": int(words[0]) << 64 | int(words[1]),
                                       "inc": state["state"]["inc"]}}
