"""Seeds for every random stream, derived from the run's seed and the stream's name.

Each stage draws from its own generator, so that changing one stage (say, the steps of one net)
does not shift the random numbers of another, and a job gives the same numbers whichever order
or process it runs in.  Python's ``hash`` is salted per process, so names are hashed with CRC-32.
"""

from __future__ import annotations

import zlib

import numpy as np


def stream_seed(seed: int, *names: str) -> np.random.SeedSequence:
    """A seed sequence for the stream ``names`` of replication ``seed``."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    keys = tuple(zlib.crc32(name.encode("utf-8")) for name in names)
    return np.random.SeedSequence(entropy=int(seed), spawn_key=keys)


def stream_rng(seed: int, *names: str) -> np.random.Generator:
    """A generator for the stream ``names`` of replication ``seed``."""
    return np.random.default_rng(stream_seed(seed, *names))


def stream_int(seed: int, *names: str) -> int:
    """A 32-bit integer seed for the stream ``names`` (for APIs that take an int)."""
    return int(stream_seed(seed, *names).generate_state(1)[0])
