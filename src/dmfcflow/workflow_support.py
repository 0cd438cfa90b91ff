"""Glue shared by the thin scripts in ``workflow/scripts``.

``run(snakemake, main)`` sends the job's output to its ``log:`` file, logs progress
with timestamps, and calls ``main(snakemake)``. A raised ``DmfcflowError`` or any
``ValueError`` (the package's input errors, e.g. ``RawDataError``, derive from it) ends
the job with its message on stderr, the traceback in the log, and a non-zero exit;
Snakemake then removes the job's half-written outputs.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import sys
import tempfile
from pathlib import Path

import numpy as np


class DmfcflowError(Exception):
    """An error whose message is meant for the user (names file/row/column/key)."""


def _log_path(snakemake):
    log = getattr(snakemake, "log", None)
    try:
        return str(log[0]) if log and len(log) else None
    except (TypeError, IndexError):
        return None


def run(snakemake, main) -> None:
    """Run ``main(snakemake)`` with stdout, stderr and logging going to the job log."""
    path = _log_path(snakemake)
    stream = open(path, "w") if path else sys.stderr
    handler = logging.StreamHandler(stream)
    handler.setFormatter(logging.Formatter("%(asctime)s %(name)s %(levelname)s %(message)s"))
    root = logging.getLogger()
    root.handlers[:] = [handler]
    root.setLevel(logging.INFO)
    with contextlib.redirect_stdout(stream), contextlib.redirect_stderr(stream):
        try:
            main(snakemake)
        except (DmfcflowError, ValueError) as err:
            logging.getLogger("dmfcflow").error(
                "%s", err, exc_info=not isinstance(err, DmfcflowError)
            )
            stream.flush()
            if path:
                print(f"dmfcflow: {err}", file=sys.__stderr__)
            sys.exit(1)
        finally:
            stream.flush()
    if path:
        stream.close()


def _to_jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return [_to_jsonable(v) for v in obj.tolist()]
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        value = float(obj)
        return value if np.isfinite(value) else None
    return obj


def write_json(data, path) -> None:
    """Write JSON atomically (sorted keys, NaN/inf as null, numpy types converted)."""
    _atomic_write_text(json.dumps(_to_jsonable(data), indent=2, sort_keys=True) + "\n", path)


def write_csv(frame, path, float_format: str = "%.10g") -> None:
    """Write a DataFrame atomically with a fixed float format (reproducible bytes)."""
    text = frame.to_csv(index=False, float_format=float_format, lineterminator="\n")
    _atomic_write_text(text, path)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _atomic_write_text(text: str, path) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(text)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
