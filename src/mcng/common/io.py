"""Atomic, deterministic writing of the pipeline's outputs.

Every output is first written to a temporary file in the destination's directory and then moved
into place with :func:`os.replace`, so an interrupted run never leaves a half-written file
behind that a later run would take for finished.  The writers are also deterministic: the same
arrays give the same bytes (``numpy.savez`` stamps the current time into the zip members, so we
write the archive ourselves with a fixed timestamp).
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import tempfile
import zipfile
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np

# The earliest time a zip archive can record: a fixed stamp keeps archives byte-identical.
_ZIP_EPOCH = (1980, 1, 1, 0, 0, 0)


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; move it onto ``path`` only if the block succeeds."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    # mkstemp creates the file private (0600); give it the mode a plain open() would.
    os.chmod(tmp, 0o666 & ~_current_umask())
    try:
        yield tmp
        os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "w") -> Iterator[IO[Any]]:
    """Open a temporary file for writing that replaces ``path`` when closed without error."""
    encoding = None if "b" in mode else "utf-8"
    newline = None if "b" in mode else "\n"
    with atomic_path(path) as tmp, open(tmp, mode, encoding=encoding, newline=newline) as handle:
        yield handle


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically (UTF-8, ``\\n`` line ends)."""
    with atomic_open(path, "w") as handle:
        handle.write(text)


def write_json(path: str | os.PathLike[str], data: Any) -> None:
    """Write ``data`` as indented, key-sorted JSON, atomically."""
    write_text(path, json.dumps(data, indent=2, sort_keys=True, default=_json_default) + "\n")


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


def save_npz(path: str | os.PathLike[str], arrays: Mapping[str, np.ndarray]) -> None:
    """Save named arrays as an ``.npz`` archive, atomically and byte-for-byte reproducibly.

    The archive is readable with :func:`numpy.load`; members are compressed.
    """
    with atomic_path(path) as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(arrays):
            buffer = io.BytesIO()
            # np.asarray, not np.ascontiguousarray: the latter turns scalars into 1-D arrays.
            array = np.asarray(arrays[name])
            if not array.flags.c_contiguous:
                array = array.copy(order="C")
            np.lib.format.write_array(buffer, array, allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=_ZIP_EPOCH)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, buffer.getvalue())


def load_npz(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Load every array of an ``.npz`` archive into a plain dict (the file is closed after)."""
    with np.load(path, allow_pickle=False) as archive:
        return {name: archive[name] for name in archive.files}


def write_csv(path: str | os.PathLike[str], frame: Any, float_format: str = "%.6g") -> None:
    """Write a pandas DataFrame as CSV, atomically, with a fixed float format."""
    with atomic_open(path, "w") as handle:
        frame.to_csv(handle, index=False, float_format=float_format, lineterminator="\n")


def write_columns_csv(path: str | os.PathLike[str], columns: Mapping[str, Any],
                      float_format: str = "%.6g") -> None:
    """Write named columns as CSV, atomically: the bytes :func:`write_csv` writes for a pandas
    frame of them, without pandas (whose import alone costs a trials job 0.5 CPU s).

    A float column is written with ``float_format`` and NaN as an empty field, an integer or
    boolean one as Python writes the number, an object one as ``str`` of each value and None
    as an empty field (pandas' nullable integers).  ``tests/unit/test_io.py`` compares it with
    pandas on every kind of value.
    """
    formatted = [_csv_fields(values, float_format) for values in columns.values()]
    with atomic_open(path, "w") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(list(columns))
        writer.writerows(zip(*formatted, strict=True))


def _csv_fields(values: Any, float_format: str) -> list[str]:
    array = np.asarray(values)
    if array.dtype.kind == "f":
        return [float_format % value if value == value else "" for value in array.tolist()]
    if array.dtype.kind in "biu":
        return [str(value) for value in array.tolist()]
    return ["" if value is None else str(value) for value in array.tolist()]


def save_figure(path: str | os.PathLike[str], figure: Any, dpi: int = 120) -> None:
    """Save a matplotlib figure atomically, without the metadata that changes between runs."""
    suffix = Path(path).suffix.lower().lstrip(".")
    metadata = {"Software": None} if suffix == "png" else {"Creator": None, "Date": None}
    with atomic_path(path) as tmp:
        figure.savefig(tmp, format=suffix, dpi=dpi, metadata=metadata, bbox_inches="tight")


def save_gif(path: str | os.PathLike[str], frames: Iterable[np.ndarray], fps: int) -> int:
    """Write RGBA ``frames`` (height x width x 4 uint8 arrays) as a looping GIF, atomically;
    return the number of frames.

    The frames are handed to Pillow exactly as matplotlib's ``PillowWriter`` does, but are
    taken from the caller, so a figure can be drawn by blitting instead of a full redraw per
    frame.  Pillow picks the format from the file name, so they go to a ``.gif`` beside the
    temporary file first.
    """
    from PIL import Image

    images = [Image.fromarray(np.ascontiguousarray(frame)) for frame in frames]
    if not images:
        raise ValueError(f"{path}: an animation needs at least one frame")
    with atomic_path(path) as tmp:
        gif = tmp.with_suffix(".gif")
        try:
            images[0].save(gif, save_all=True, append_images=images[1:],
                           duration=int(1000 / fps), loop=0)
            os.replace(gif, tmp)
        finally:
            gif.unlink(missing_ok=True)
    return len(images)
