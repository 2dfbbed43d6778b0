"""Ctrl-C stops a Snakemake run wherever its main thread is.

Snakemake 9 loses a SIGINT in two places of its main thread, and the run then goes on to the
end as if nothing had been pressed:

- its terminal log handler (``snakemake.logging.ColorizingTextHandler.emit``) catches
  ``KeyboardInterrupt`` and ignores it, so a Ctrl-C that lands while a message is written is
  dropped -- likely when the output is a pipe nobody reads for a while (a log written by a
  parent process at the end), since the main thread then waits in that write;
- part of every scheduler pass runs through a persistent ``asyncio.Runner``, and while Python's
  default SIGINT handler is installed, ``Runner.run`` swaps in its own, which turns the SIGINT
  into cancelling the pass's task; a task that ends anyway keeps the interrupt to itself.

Seen in CI (2026-12-18): a ``-j1`` run sent SIGINT while a gas trained ran to completion.
:func:`keep_interrupts` installs a SIGINT handler that raises ``KeyboardInterrupt`` as the
default one does, and counts; ``asyncio.Runner`` leaves a handler that is not the default
alone.  And it wraps the log handler's ``emit`` so that an interrupt that arrived during the
call is raised again after it, in the main thread.  Snakemake's scheduler then stops the run as
it does for a Ctrl-C anywhere else.  Installed by ``workflow/rules/common.smk``; it knows
nothing of this workflow.
"""

from __future__ import annotations

import signal
import threading
from typing import Any

PATCHED = "_mcng_keeps_interrupts"
_interrupts = 0


def interrupt(signum: int, frame: Any) -> None:
    """SIGINT's handler: count, then raise ``KeyboardInterrupt`` as Python's default does."""
    global _interrupts
    _interrupts += 1
    raise KeyboardInterrupt


def interrupts_so_far() -> int:
    """How many SIGINTs :func:`interrupt` has handled in this process."""
    return _interrupts


def keep_interrupts(handler_class: Any = None) -> bool:
    """Install :func:`interrupt` for SIGINT (in the main thread, over Python's default only) and
    make ``handler_class.emit`` (default: Snakemake's ``ColorizingTextHandler``) raise again an
    interrupt it swallowed.  Returns whether both are in place now.  Idempotent.
    """
    if handler_class is None:
        from snakemake.logging import ColorizingTextHandler as handler_class
    handler_installed = _install_handler()
    emit = getattr(handler_class, "emit", None)
    if emit is None:
        return False
    if not getattr(emit, PATCHED, False):
        handler_class.emit = _reraising(emit)
    return handler_installed


def _install_handler() -> bool:
    if threading.current_thread() is not threading.main_thread():
        return False
    current = signal.getsignal(signal.SIGINT)
    if current is interrupt:
        return True
    if current is not signal.default_int_handler:
        return False  # someone else's handler: theirs to keep
    signal.signal(signal.SIGINT, interrupt)
    return True


def _reraising(emit: Any) -> Any:
    def emit_keeping_interrupts(self: Any, record: Any) -> None:
        before = _interrupts
        emit(self, record)
        # Only the main thread runs signal handlers; another thread's message that happened to
        # overlap an interrupt is not where it was lost.
        if _interrupts != before and threading.current_thread() is threading.main_thread():
            raise KeyboardInterrupt

    setattr(emit_keeping_interrupts, PATCHED, True)
    emit_keeping_interrupts.__doc__ = emit.__doc__
    emit_keeping_interrupts.__wrapped__ = emit
    return emit_keeping_interrupts
