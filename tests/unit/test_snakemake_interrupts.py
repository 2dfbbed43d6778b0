"""workflow/snakemake_interrupts.py: a Ctrl-C is not lost in Snakemake's main thread."""

from __future__ import annotations

import asyncio
import io
import logging
import signal
import threading

import pytest
from snakemake.logging import ColorizingTextHandler
from workflow_modules import load_workflow_module


def load_module():
    return load_workflow_module("snakemake_interrupts")


class Handler(ColorizingTextHandler):
    """Snakemake's terminal handler, subclassed so that the patch stays in the test."""


class SigintOnWrite(io.StringIO):
    """A stream that receives a Ctrl-C while a message is written to it."""

    def write(self, text: str) -> int:
        signal.raise_signal(signal.SIGINT)
        return super().write(text)


@pytest.fixture
def module():
    original_handler = signal.getsignal(signal.SIGINT)
    # As in a Snakemake started from a terminal; the tests may run with SIGINT ignored (a
    # shell's background command), which keep_interrupts leaves as it is.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    yield load_module()
    signal.signal(signal.SIGINT, original_handler)
    if "emit" in Handler.__dict__:  # the wrap, on the test's subclass only
        del Handler.emit


def record(message: str = "Select jobs to execute...") -> logging.LogRecord:
    return logging.LogRecord("snakemake", logging.INFO, __file__, 1, message, None, None)


def handler_on(stream) -> Handler:
    return Handler(nocolor=True, stream=stream)


def test_snakemakes_log_handler_swallows_a_ctrl_c(module):
    """Why the fix exists; fails if Snakemake stops swallowing it (then the wrap is moot)."""
    handler_on(SigintOnWrite()).emit(record())  # no KeyboardInterrupt


def test_a_ctrl_c_during_a_log_message_is_raised_after_it(module):
    assert module.keep_interrupts(Handler)
    stream = SigintOnWrite()
    with pytest.raises(KeyboardInterrupt):
        handler_on(stream).emit(record())
    assert module.interrupts_so_far() == 1
    # Without an interrupt a message is written as before.
    quiet = io.StringIO()
    handler_on(quiet).emit(record("Finished jobid: 3"))
    assert "Finished jobid: 3" in quiet.getvalue()


def test_a_message_of_another_thread_is_left_alone(module):
    """Signals are handled in the main thread; a message of a job thread that overlaps one is
    not where it was lost, and must not raise there."""
    module.keep_interrupts(Handler)
    entered, release = threading.Event(), threading.Event()

    class Slow(io.StringIO):
        def write(self, text: str) -> int:
            entered.set()
            release.wait(5)
            return super().write(text)

    failures = []

    def emit_in_thread() -> None:
        try:
            handler_on(Slow()).emit(record())
        except BaseException as error:  # the test reports whatever it caught
            failures.append(error)

    thread = threading.Thread(target=emit_in_thread)
    thread.start()
    assert entered.wait(5)
    with pytest.raises(KeyboardInterrupt):
        signal.raise_signal(signal.SIGINT)  # handled here, in the main thread
    release.set()
    thread.join(5)
    assert failures == []


def test_asyncio_keeps_the_handler_and_a_ctrl_c_in_a_pass_stops_it(module):
    """With Python's default handler, asyncio.Runner turns a SIGINT into cancelling its task,
    and a task that ends anyway keeps it; with ours it stays a KeyboardInterrupt."""

    async def a_pass_that_ends_anyway() -> str:
        try:
            signal.raise_signal(signal.SIGINT)
            await asyncio.sleep(0.01)
        except asyncio.CancelledError:
            pass
        return "done"

    signal.signal(signal.SIGINT, signal.default_int_handler)
    with asyncio.Runner() as runner:
        assert runner.run(a_pass_that_ends_anyway()) == "done"  # lost

    assert module.keep_interrupts(Handler)
    with asyncio.Runner() as runner, pytest.raises(KeyboardInterrupt):
        runner.run(a_pass_that_ends_anyway())


def test_keep_interrupts_is_idempotent_and_leaves_a_foreign_or_ignoring_handler(module):
    assert module.keep_interrupts(Handler) and module.keep_interrupts(Handler)
    wrapped = Handler.emit
    assert module.keep_interrupts(Handler) and Handler.emit is wrapped

    def theirs(signum, frame):
        pass

    for other in (theirs, signal.SIG_IGN):  # a run started to ignore Ctrl-C keeps ignoring it
        signal.signal(signal.SIGINT, other)
        assert not module.keep_interrupts(Handler)
        assert signal.getsignal(signal.SIGINT) is other
