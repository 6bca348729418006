"""Reports as files: canonical JSON, atomic writes, the report header (a leaf: imports nothing from admsel).

Every report field is a plain type. The machine-dependent fields are grouped under ``timing`` and
``versions`` (:data:`TIMING_KEYS`); with those two removed, the same input gives the same JSON on
the same machine (another CPU may differ in the last bits of a float).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

TIMING_KEYS = ("timing", "versions")


def header(schema: str, spec) -> dict:
    """``{schema, name, spec_file, spec_sha256}`` of a report on ``spec`` (anything with name, file, sha256)."""
    return {"schema": schema, "name": spec.name, "spec_file": spec.file, "spec_sha256": spec.sha256}


def to_json(report: dict) -> str:
    """Canonical JSON: sorted keys, two-space indent, trailing newline; NaN refused."""
    return json.dumps(report, indent=2, sort_keys=True, allow_nan=False, default=_plain) + "\n"


def _plain(x):
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def report_document(path: str | Path) -> dict | None:
    """A JSON report file's top-level mapping, or None (not ``.json``, unreadable, not JSON, not a mapping).

    For the places that take a report where a plain file may stand too (``--A``, verify's target) and
    read a key or two of it; they say what is wrong with a key themselves.
    """
    if not str(path).endswith(".json"):
        return None
    try:
        doc = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) else None


def write_atomic(path: str | Path, text) -> None:
    """Write ``text`` (or bytes, e.g. a PNG, or an iterable of text chunks, for a large file) to ``path`` via a
    temporary file in the same folder, fsync and rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # an ordinary file, not mkstemp's 0600
    try:
        with (os.fdopen(fd, "wb") if isinstance(text, bytes) else os.fdopen(fd, "w", encoding="utf-8")) as fh:
            if isinstance(text, (str, bytes)):
                fh.write(text)
            else:
                for chunk in text:
                    fh.write(chunk)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text(path: str | Path, text: str) -> Path:
    """Write a text file atomically (:func:`write_atomic`: a temporary file, fsync, rename).

    Args:
        path: the file to write (its folder is created).
        text: the text (UTF-8).

    Returns:
        The path written.
    """
    write_atomic(path, text)
    return Path(path)


def write_json(path: str | Path, data: dict) -> Path:
    """Write a report as canonical JSON (:func:`to_json`), atomically.

    Canonical: sorted keys, two-space indent, a trailing newline; numpy scalars and arrays become
    plain numbers and lists.

    Args:
        path: the file to write (its folder is created).
        data: the report (plain types and numpy values).

    Returns:
        The path written.

    Raises:
        ValueError: a NaN or infinite number in ``data``.
        TypeError: a value that is not JSON serialisable.
    """
    write_atomic(path, to_json(data))
    return Path(path)


def strip_timing(report: dict) -> dict:
    """The report without its machine-dependent groups (for comparisons)."""
    return {k: v for k, v in report.items() if k not in TIMING_KEYS}
