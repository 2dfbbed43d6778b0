"""A stage's log file that also receives the traceback of whatever made the stage fail.

Snakemake shows a failed script's traceback on its own terminal only; the stage's log under
``logs/`` would stay empty, and on a cluster the terminal output is in yet another file.
Every workflow script therefore opens its log with :func:`stage_log`.
"""

from __future__ import annotations

import contextlib
import os
import traceback
from collections.abc import Iterator
from typing import TextIO


@contextlib.contextmanager
def stage_log(path: str | os.PathLike[str]) -> Iterator[TextIO]:
    """Open ``path`` for writing; an exception leaving the block is logged, then re-raised."""
    with open(path, "w", encoding="utf-8") as log:
        try:
            yield log
        except BaseException:
            log.write(f"\nstage failed:\n{traceback.format_exc()}")
            log.flush()
            raise
